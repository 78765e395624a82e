// Absolute position factor: the paper's NR5G factor (loose coupling: the
// EKF's ue_pose or a receiver fix) and the RSSI pose factor (sec. 3.3.2).
// A measurement taken dt after the keyframe is predicted with its velocity:
//   r = L (p + v dt + R_BtoW l - z),   l = p_AinB (antenna) or 0 (base),
// L the inverse Cholesky factor of the 2x2 (planar) or 3x3 covariance.
// Parameter blocks: q(4) p(3) v(3). Autodiff: cheap, and exact.
#pragma once

#include <ceres/autodiff_cost_function.h>
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "nr5g/nav/measurements.hpp"

namespace nr5g::factor_graph {

struct PositionResidual {
  PositionResidual(const nav::PositionFix& fix, const Eigen::Vector3d& p_AinB, double dt_s)
      : z(fix.p_inW), dt(dt_s), m(fix.planar ? 2 : 3) {
    lever = fix.point == nav::FixPoint::Antenna ? p_AinB : Eigen::Vector3d::Zero();
    const Eigen::MatrixXd C = fix.cov.topLeftCorner(m, m);
    const Eigen::MatrixXd Linv = Eigen::LLT<Eigen::MatrixXd>(C).matrixL().solve(Eigen::MatrixXd::Identity(m, m));
    sqrt_info.setZero();
    sqrt_info.topLeftCorner(m, m) = Linv;
  }
  template <typename T>
  bool operator()(const T* q_ptr, const T* p_ptr, const T* v_ptr, T* res) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(q_ptr);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> p(p_ptr), v(v_ptr);
    const Eigen::Matrix<T, 3, 1> e = p + v * T(dt) + q * lever.cast<T>() - z.cast<T>();
    const Eigen::Matrix<T, 3, 1> w = sqrt_info.cast<T>() * e;
    for (int i = 0; i < m; ++i) res[i] = w[i];
    return true;
  }
  static ceres::CostFunction* create(const nav::PositionFix& fix, const Eigen::Vector3d& p_AinB, double dt_s) {
    auto* f = new PositionResidual(fix, p_AinB, dt_s);
    return new ceres::AutoDiffCostFunction<PositionResidual, ceres::DYNAMIC, 4, 3, 3>(f, f->m);
  }

  Eigen::Vector3d z, lever;
  Eigen::Matrix3d sqrt_info;
  double dt;
  int m;
};

}  // namespace nr5g::factor_graph
