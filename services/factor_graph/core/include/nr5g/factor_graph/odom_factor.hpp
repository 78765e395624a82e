// Wheel-odometry velocity factor at a keyframe: r = (R_BtoW^T v - z) / sigma,
// z = (v_x, 0, 0) with sigmas (v_sigma, nh_sigma, nh_sigma) in the
// non-holonomic mode (a skid-steer base does not slide sideways or jump),
// else the measured v_B with v_sigma on every axis. Blocks: q(4) v(3).
#pragma once

#include <ceres/autodiff_cost_function.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace nr5g::factor_graph {

struct OdomResidual {
  OdomResidual(const Eigen::Vector3d& v_B, double v_sigma, bool nonholonomic, double nh_sigma)
      : z(nonholonomic ? Eigen::Vector3d(v_B.x(), 0.0, 0.0) : v_B) {
    inv_sigma = Eigen::Vector3d::Constant(1.0 / v_sigma);
    if (nonholonomic) inv_sigma.tail<2>().setConstant(1.0 / nh_sigma);
  }
  template <typename T>
  bool operator()(const T* q_ptr, const T* v_ptr, T* res) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(q_ptr);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> v(v_ptr);
    const Eigen::Matrix<T, 3, 1> vb = q.conjugate() * v;
    for (int i = 0; i < 3; ++i) res[i] = (vb[i] - T(z[i])) * T(inv_sigma[i]);
    return true;
  }
  static ceres::CostFunction* create(const Eigen::Vector3d& v_B, double v_sigma, bool nonholonomic, double nh_sigma) {
    return new ceres::AutoDiffCostFunction<OdomResidual, 3, 4, 3>(
        new OdomResidual(v_B, v_sigma, nonholonomic, nh_sigma));
  }
  Eigen::Vector3d z, inv_sigma;
};

}  // namespace nr5g::factor_graph
