// Cramér-Rao bounds: ToA for a set of REs and an SNR, and the position error
// bound / DOP for a gNB geometry (docs/radio.md, "The bound").
#pragma once

#include <vector>

#include <Eigen/Core>

#include "nr5g/radio/numerology.hpp"
#include "nr5g/radio/prs.hpp"

namespace nr5g::radio {

/// RMS bandwidth β = sqrt(mean(f²) − mean(f)²) of equal-power REs at these frequencies.
double rms_bandwidth_hz(const std::vector<double>& freqs_hz);
/// β of a PRS resource (all its REs, repeats counted). Flat spectrum: ≈ B/√12.
double rms_bandwidth_hz(const PrsResource& res, const Numerology& num);

/// σ_τ >= 1 / (2π·β·sqrt(2·SNR_out)), SNR_out = E/N0 over all REs (linear).
/// Valid above ≈ 10 dB output SNR (below it the ML estimator has outliers).
double toa_crlb_s(double rms_bandwidth_hz, double snr_out_linear);
/// c·σ_τ.
double range_crlb_m(double rms_bandwidth_hz, double snr_out_linear);

struct GeometryBound {
  Eigen::Matrix3d cov_p_m2;   // bound on the position covariance
  double clock_var_m2 = 0.0;  // bound on the clock-bias variance (unknown_clock)
  double peb_m = 0.0;         // sqrt(tr cov)
  double heb_m = 0.0;         // sqrt(cov_xx + cov_yy)
  double veb_m = 0.0;         // sqrt(cov_zz)
  bool observable = false;    // false when the information matrix is singular
};

/// J = Σ u_i u_iᵀ / σ_i² (+ clock column when `unknown_clock`) + e_z e_zᵀ/σ_z²
/// when z_prior_sigma_m > 0. Returns the inverse's blocks.
GeometryBound position_bound(const std::vector<Eigen::Vector3d>& p_GinW, const std::vector<double>& sigma_m,
                             const Eigen::Vector3d& p_UinW, bool unknown_clock, double z_prior_sigma_m = 0.0);

struct Dop {
  double hdop = 0.0, vdop = 0.0, pdop = 0.0;
};
/// DOP with unit range σ (z prior σ in the same units: z_prior_sigma / σ_range).
Dop dilution_of_precision(const std::vector<Eigen::Vector3d>& p_GinW, const Eigen::Vector3d& p_UinW, bool unknown_clock,
                          double z_prior_sigma_ratio = 0.0);

}  // namespace nr5g::radio
