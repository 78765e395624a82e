// The timing errors of a real network that the emulator adds to every PRS
// delay (docs/radio.md, "Timing errors"), and the survey error of the gNB
// positions the network announces. The truth stays here: no receiver or
// estimator reads `channel:`.
//
//   τ_meas = d/c + δ_sync,g(t) + TEG_tx,g + TEG_rx + b_UE(t) (+ NLoS excess)
//
// b_UE: the UE clock against network time, an oscillator under network
// tracking (two states, x = b − b0 and the fractional frequency error f):
//   ẋ = −x/τ_b + f,   ḟ = −f/τ_f + w,   E[w(t)w(s)] = (2σ_f²/τ_f)·δ(t − s)
// stationary: σ_f² for f, σ_x² = σ_f²·τ_b²·τ_f/(τ_b + τ_f) for x;
// b0 ~ N(0, σ_b0²) once. Exact discretisation over any step.
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "nr5g/common/config.hpp"
#include "nr5g/radio/cells.hpp"

namespace nr5g::gnb_emulator {

struct UeClockConfig {
  double offset_sigma_ns = 0.0;          // σ_b0: the static part, drawn once
  double frequency_sigma_ppb = 0.0;      // σ_f: residual frequency error after AFC (stationary)
  double frequency_time_constant_s = 5;  // τ_f
  double tracking_time_constant_s = 1;   // τ_b: the UE's DL timing loop
  bool enabled() const { return offset_sigma_ns > 0.0 || frequency_sigma_ppb > 0.0; }
};

/// Where each gNB's PRS is emulated: every gNB at the epoch stamp's antenna
/// position (the paper's idealisation), or each at its own slot's.
enum class SlotGeometry { Epoch, Slot };

struct TimingConfig {
  UeClockConfig ue_clock;
  double gnb_tx_teg_sigma_ns = 0.0;  // per-gNB Tx timing error group, static, drawn once
  double ue_rx_teg_sigma_ns = 0.0;   // the UE's Rx TEG, static, common to all gNBs
  SlotGeometry slot_geometry = SlotGeometry::Epoch;
  double survey_horizontal_sigma_m = 0.0;  // announced gNB position error, per axis
  double survey_vertical_sigma_m = 0.0;
};

/// The truth of a positioning reference unit (`channel.pru`, docs/radio.md,
/// "The PRU"): where it truly is against its surveyed point, its own Rx TEG.
/// Its clock is a UE's (the `ue_clock` model, its own draws).
struct PruTruthConfig {
  double survey_horizontal_sigma_m = 0.0;  // true = surveyed + N(0, σ_h²) per horizontal axis
  double survey_vertical_sigma_m = 0.0;
  double rx_teg_sigma_ns = 0.0;  // the PRU's own Rx TEG, static, common to all gNBs
};

/// A deployed PRU as the deployment states it (the scenario's `pru:`,
/// resolved by the RunConfig): its id (robot_id of its PRS), surveyed
/// antenna position and observation rate. Its truth (survey error, Rx TEG)
/// is the emulator's `channel.pru`.
struct PruSite {
  uint32_t id = 0;
  Eigen::Vector3d p_surveyed = Eigen::Vector3d::Zero();
  int every_n_epochs = 25;
};

/// Reads `channel.pru` of the `channel:` node `c` (the caller checks c).
PruTruthConfig parse_pru_truth(const config::Node& c);

/// Reads `ue_clock`, `teg`, `slot_geometry` and `survey_error` of the
/// `channel:` node `c` (the caller checks c for unknown keys).
TimingConfig parse_timing(const config::Node& c);

/// The UE clock b_UE(t) of the model above. Advanced on the epoch grid
/// (forward only); offset_s(t) extrapolates with the current frequency
/// error inside an epoch (the slots are ≤ 1 ms after its stamp).
class UeClock {
 public:
  UeClock(const UeClockConfig& cfg, uint64_t seed);
  /// Moves the state to `stamp_ns` (an earlier or equal stamp: no change).
  void advance(int64_t stamp_ns);
  /// b_UE at `stamp_ns` ≥ the last advance (s).
  double offset_s(int64_t stamp_ns) const;
  double frequency() const { return x_[1]; }
  double static_offset_s() const { return b0_s_; }
  /// Stationary σ of x = b − b0 (s), from the model's constants.
  static double stationary_sigma_s(const UeClockConfig& cfg);
  /// Stationary covariance of (x (s), f (1)).
  static Eigen::Matrix2d stationary_covariance(const UeClockConfig& cfg);
  /// The exact discretisation over dt (s): (x, f)' = Φ (x, f) + w, w ~ N(0, Q).
  struct Transition {
    Eigen::Matrix2d phi = Eigen::Matrix2d::Identity();
    Eigen::Matrix2d q = Eigen::Matrix2d::Zero();
  };
  static Transition transition(const UeClockConfig& cfg, double dt);

 private:
  UeClockConfig cfg_;
  std::mt19937_64 rng_;
  double b0_s_ = 0.0;
  Eigen::Vector2d x_ = Eigen::Vector2d::Zero();  // [x (s), f (1)]
  int64_t last_ns_ = INT64_MIN;
};

/// The positions the network announces (nr5g/cell_info): the true ones plus
/// a survey error N(0, σ_h²) per horizontal axis and N(0, σ_v²) vertically,
/// drawn once from `seed`. The emulator keeps the truth.
std::vector<radio::CellConfig> surveyed_cells(const std::vector<radio::CellConfig>& truth, const TimingConfig& timing,
                                              uint64_t seed);

}  // namespace nr5g::gnb_emulator
