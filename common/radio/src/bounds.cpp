#include "nr5g/radio/bounds.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

namespace nr5g::radio {

double rms_bandwidth_hz(const std::vector<double>& freqs_hz) {
  if (freqs_hz.empty()) return 0.0;
  double s = 0.0, s2 = 0.0;
  for (double f : freqs_hz) {
    s += f;
    s2 += f * f;
  }
  const double n = static_cast<double>(freqs_hz.size());
  const double mean = s / n;
  return std::sqrt(std::max(0.0, s2 / n - mean * mean));
}

double rms_bandwidth_hz(const PrsResource& res, const Numerology& num) {
  std::vector<double> f;
  for (const PrsRe& re : prs_resource_elements(res, 0, 0)) f.push_back(re.k * num.scs_hz());
  return rms_bandwidth_hz(f);
}

double toa_crlb_s(double beta_hz, double snr_out_linear) {
  return 1.0 / (2.0 * M_PI * beta_hz * std::sqrt(2.0 * snr_out_linear));
}

double range_crlb_m(double beta_hz, double snr_out_linear) {
  return kSpeedOfLight_mps * toa_crlb_s(beta_hz, snr_out_linear);
}

GeometryBound position_bound(const std::vector<Eigen::Vector3d>& p_GinW, const std::vector<double>& sigma_m,
                             const Eigen::Vector3d& p_UinW, bool unknown_clock, double z_prior_sigma_m) {
  if (p_GinW.size() != sigma_m.size()) throw std::invalid_argument("position_bound: one sigma per gNB");
  Eigen::Matrix4d info = Eigen::Matrix4d::Zero();
  for (std::size_t i = 0; i < p_GinW.size(); ++i) {
    Eigen::Vector4d h;
    h.head<3>() = (p_UinW - p_GinW[i]).normalized();
    h(3) = 1.0;
    info += h * h.transpose() / (sigma_m[i] * sigma_m[i]);
  }
  if (z_prior_sigma_m > 0.0) info(2, 2) += 1.0 / (z_prior_sigma_m * z_prior_sigma_m);
  GeometryBound b;
  const int n = unknown_clock ? 4 : 3;
  const Eigen::MatrixXd j = info.topLeftCorner(n, n);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(j);
  if (!lu.isInvertible()) return b;
  const Eigen::MatrixXd cov = lu.inverse();
  b.cov_p_m2 = cov.topLeftCorner<3, 3>();
  if (unknown_clock) b.clock_var_m2 = cov(3, 3);
  b.peb_m = std::sqrt(b.cov_p_m2.trace());
  b.heb_m = std::sqrt(b.cov_p_m2(0, 0) + b.cov_p_m2(1, 1));
  b.veb_m = std::sqrt(b.cov_p_m2(2, 2));
  b.observable = true;
  return b;
}

Dop dilution_of_precision(const std::vector<Eigen::Vector3d>& p_GinW, const Eigen::Vector3d& p_UinW, bool unknown_clock,
                          double z_prior_sigma_ratio) {
  const GeometryBound b =
      position_bound(p_GinW, std::vector<double>(p_GinW.size(), 1.0), p_UinW, unknown_clock, z_prior_sigma_ratio);
  return {b.heb_m, b.veb_m, b.peb_m};
}

}  // namespace nr5g::radio
