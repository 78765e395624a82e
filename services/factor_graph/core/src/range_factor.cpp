#include "nr5g/factor_graph/range_factor.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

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

NlosMixtureRangeFactor::NlosMixtureRangeFactor(const nav::RangeMeasurement& m, const Eigen::Vector3d& p_AinB, bool tdoa,
                                               double score, double excess_mean_m, double excess_sigma_m)
    : range_(m, p_AinB, tdoa), sigma_m_(m.sigma_m), mean_m_(excess_mean_m), sigma_n_m_(excess_sigma_m) {
  set_num_residuals(2);
  *mutable_parameter_block_sizes() = range_.parameter_block_sizes();
  const double s = std::clamp(score, 1e-6, 1.0 - 1e-6);
  log_w_los_ = std::log(1.0 - s) - std::log(sigma_m_);
  log_w_nlos_ = std::log(s) - std::log(sigma_n_m_);
}

bool NlosMixtureRangeFactor::nlos_at(double const* const* par) const {
  double r = 0.0;
  if (!range_.Evaluate(par, &r, nullptr)) return false;
  const double e = r * sigma_m_, rn = (e + mean_m_) / sigma_n_m_;
  return 0.5 * rn * rn - log_w_nlos_ < 0.5 * r * r - log_w_los_;
}

bool NlosMixtureRangeFactor::Evaluate(double const* const* par, double* residuals, double** jac) const {
  double r = 0.0;
  if (!range_.Evaluate(par, &r, jac)) return false;  // jac now holds d r_LoS / d x (one row per block)
  const double e = r * sigma_m_, rn = (e + mean_m_) / sigma_n_m_;
  const bool nlos = 0.5 * rn * rn - log_w_nlos_ < 0.5 * r * r - log_w_los_;
  const double l_max = std::max(log_w_los_, log_w_nlos_);
  residuals[0] = nlos ? rn : r;
  residuals[1] = std::sqrt(2.0 * (l_max - (nlos ? log_w_nlos_ : log_w_los_)));
  if (jac == nullptr) return true;
  const double scale = nlos ? sigma_m_ / sigma_n_m_ : 1.0;  // d rn / d r
  const std::vector<int32_t>& sizes = parameter_block_sizes();
  for (std::size_t b = 0; b < sizes.size(); ++b) {
    if (jac[b] == nullptr) continue;
    const int n = sizes[b];
    // Row 0 is in place (RangeFactor wrote one row of n); move it into the
    // 2 x n row-major block and add the constant's zero row.
    for (int i = n - 1; i >= 0; --i) jac[b][i] *= scale;
    for (int i = 0; i < n; ++i) jac[b][n + i] = 0.0;
  }
  return true;
}

}  // namespace nr5g::factor_graph
