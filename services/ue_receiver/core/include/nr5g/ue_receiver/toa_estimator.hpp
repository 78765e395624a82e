// PRS time-of-arrival estimation for one gNB (docs/radio.md, "Estimator"):
// least-squares channel estimate at the PRS REs (Y_k·r_k*), zero-padded IFFT
// to a delay profile, then either
//   FirstPathSubsample (`default`): the strongest path is refined to the
//     maximum of the matched-filter output |Σ_k H_k e^{j2π f_k τ}|² (Newton
//     steps: the ML delay for one path) and cancelled; an earlier path in the
//     residual above the detection thresholds replaces it (refined the same
//     way on the residual) - first-path detection without sidelobe false
//     alarms; or
//   WholeSamplePeak (`paper`): the strongest correlation peak on the N_FFT
//     sample grid, no interpolation (error ≈ uniform over one sample).
#pragma once

#include <cmath>
#include <complex>
#include <limits>
#include <vector>

#include "nr5g/radio/cells.hpp"
#include "nr5g/radio/prs.hpp"

namespace nr5g::ue_receiver {

enum class ToaMethod { FirstPathSubsample, WholeSamplePeak };

struct ToaEstimatorConfig {
  ToaMethod method = ToaMethod::FirstPathSubsample;
  int oversample = 2;               // zero-padding factor over the next power of two >= N_sc
  double first_path_rel_db = 10.0;  // first path within this of the strongest peak
  double first_path_snr_db = 12.0;  // ... and this far above the noise floor (false alarms)
  double search_back_ns = 300.0;    // how far before the strongest peak to look
  double search_window_ns = 500.0;  // ± around the expected delay when one is given (0: all)
  int refine_iterations = 4;        // Newton steps on the matched-filter output
  double min_snr_db = 10.0;         // below: no ToA (the bound no longer holds)
  double range_sigma_floor_m = 0.01;
  // NLoS evidence (first_path only; docs/radio.md, "NLoS evidence"): the
  // delay profile from search_back_ns before the strongest path to this far
  // after it, bins within evidence_dynamic_range_db of the strongest path
  // and first_path_snr_db above the noise floor.
  double evidence_window_ns = 600.0;
  double evidence_dynamic_range_db = 20.0;
};

/// What the channel impulse response says about the link (docs/radio.md,
/// "NLoS evidence"), from the delay profile the estimator forms anyway.
/// NaN where not computed (whole-sample method, no detection).
struct NlosEvidence {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double first_path_rel_db = kNaN;   // first path's power over the strongest's (dB, <= 0; 0: they are one)
  double strongest_delay_s = kNaN;   // strongest path's delay after the first (s, >= 0)
  double rms_delay_spread_s = kNaN;  // of the power-delay profile: fitted paths + residual bins above threshold
  double kurtosis = kNaN;            // of |g(tau)| over the evidence window (a single spike: large)
  bool valid() const { return std::isfinite(first_path_rel_db); }
};

struct ToaEstimate {
  bool ok = false;
  double toa_s = std::numeric_limits<double>::quiet_NaN();  // unwrapped when expected given
  double snr_out_db = 0.0;                                  // estimated, after combining all REs
  double range_crlb_m = 0.0;                                // the bound at the estimated SNR
  double range_sigma_m = 0.0;  // reported σ: max(floor, bound) (+ Δ/√12 for whole-sample)
  NlosEvidence evidence;       // first_path only
};

class ToaEstimator {
 public:
  ToaEstimator(const radio::RadioConfig& radio, ToaEstimatorConfig cfg);

  /// `res` in the order of `reference` (prs_resource_elements()). The delay
  /// is ambiguous modulo T_u = 1/Δf; when expected_toa_s is finite the
  /// estimate is unwrapped to the nearest candidate (3GPP's expected RSTD
  /// and its uncertainty play this role in LPP assistance data).
  ToaEstimate estimate(const std::vector<std::complex<float>>& res, const std::vector<radio::PrsRe>& reference,
                       double expected_toa_s = std::numeric_limits<double>::quiet_NaN());

  const ToaEstimatorConfig& config() const { return cfg_; }
  /// Sample period of the whole-sample grid (1 / (N_FFT·Δf)).
  double sample_period_s() const { return 1.0 / num_.sample_rate_hz(); }
  double rms_bandwidth_hz() const { return beta_hz_; }

 private:
  radio::Numerology num_;
  ToaEstimatorConfig cfg_;
  double beta_hz_ = 0.0;
  int n_sc_ = 0;
  std::vector<std::complex<double>> h_, x_, tmp_;
  std::vector<int> count_;
  std::vector<double> p_, scratch_;
  std::vector<std::complex<double>> h_res_;

  struct Path {
    double tau_s = 0.0;
    std::complex<double> g;  // matched-filter output at tau_s (|g|^2: its peak in the delay profile)
  };
  /// The evidence from the first delay profile (tmp_) and the fitted paths
  /// (`first` equal to `strongest` when no earlier path was found).
  NlosEvidence evidence(const Path& strongest, const Path& first, bool two_paths, double noise_floor) const;
  double refine(const std::vector<std::complex<double>>& h, const std::vector<double>& p, std::size_t bin, double& peak,
                std::complex<double>& g) const;
  void delay_profile(const std::vector<std::complex<double>>& h, std::vector<double>& p);
};

}  // namespace nr5g::ue_receiver
