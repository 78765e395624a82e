#include "nr5g/factor_graph/range_factor.hpp"

#include "nr5g/factor_graph/so3_manifold.hpp"
#include "nr5g/nav/so3.hpp"

namespace nr5g::factor_graph {

RangeFactor::RangeFactor(const nav::RangeMeasurement& m, const Eigen::Vector3d& p_AinB, bool tdoa)
    : p_GinW_(m.p_GinW), p_AinB_(p_AinB), range_m_(m.range_m), inv_sigma_(1.0 / m.sigma_m), tdoa_(tdoa) {
  set_num_residuals(1);
  mutable_parameter_block_sizes()->push_back(4);
  mutable_parameter_block_sizes()->push_back(3);
  if (tdoa_) mutable_parameter_block_sizes()->push_back(1);
}

bool RangeFactor::Evaluate(double const* const* par, double* residuals, double** jac) const {
  const Eigen::Map<const Eigen::Quaterniond> q(par[0]);
  const Eigen::Map<const Eigen::Vector3d> p(par[1]);
  const Eigen::Matrix3d R = q.toRotationMatrix();
  const Eigen::Vector3d d = p + R * p_AinB_ - p_GinW_;
  const double n = d.norm();
  const double c = tdoa_ ? par[2][0] : 0.0;
  residuals[0] = (n + c - range_m_) * inv_sigma_;
  if (jac == nullptr) return true;
  const Eigen::RowVector3d u = (n > 1e-9 ? Eigen::Vector3d(d / n) : Eigen::Vector3d::Zero()).transpose();
  if (jac[0] != nullptr) {
    // R Exp(th) l ~ R l - R [l]x th
    const Eigen::Matrix<double, 1, 3> J_th = -inv_sigma_ * u * R * nav::so3::skew(p_AinB_);
    {
      Eigen::Map<Eigen::Matrix<double, 1, 4>> out_(jac[0]);
      out_ = tangent_to_ambient<1>(J_th, Eigen::Quaterniond(q));
    }
  }
  if (jac[1] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 1, 3>> out_(jac[1]);
    out_ = inv_sigma_ * u;
  }
  if (tdoa_ && jac[2] != nullptr) jac[2][0] = inv_sigma_;
  return true;
}

}  // namespace nr5g::factor_graph
