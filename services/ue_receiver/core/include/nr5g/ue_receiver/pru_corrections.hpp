// Applying a PRU's differential corrections (nr5g/pru_corrections; docs/radio.md,
// "The PRU") to the UE's ranges: the correction of the range's gNB is
// subtracted, and the range's variance grows by the correction's own, an age
// term and a decorrelation term for the robot–PRU distance d:
//
//   σ² = σ_range² + σ_c² + q_age·age + σ_d0² + (d·σ_d100 / 100 m)²
//
// (multipath, the PRU's survey error's projection and the gNB survey error's
// differential are local: what the PRU measured holds less the farther the
// UE is). A corrected range is marked (MEAS_PRU_CORRECTED, the applied
// correction) so factor_graph receives corrected ranges and honest σ through
// nr5g/ue_measurements. The corrections are relative (up to a term common to
// every gNB): only a TDoA receiver can use them, so `enabled` needs
// multilateration.mode: tdoa. Bad input is refused per gNB with a named reason.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "nr5g/common/config.hpp"
#include "nr5g/radio/pru_corrections.hpp"

namespace nr5g::ue_receiver {

struct RangeResult;

struct PruCorrectionConfig {
  bool enabled = false;
  int64_t max_age_ns = 3'000'000'000;          // older corrections are refused
  int64_t max_future_ns = 100'000'000;         // stamps this far after the receiver's clock are absurd
  double age_sigma_m_per_sqrt_s = 0.02;        // q_age = this² (m²/s): the drift since the PRU's update
  double decorrelation_sigma_m = 0.05;         // σ_d0: at the PRU (its survey error, its multipath bias)
  double decorrelation_sigma_per_100m = 0.05;  // σ_d100: grows linearly with the robot–PRU distance
  double max_correction_m = 30.0;              // larger: refused (no network's sync + TEG is that far off)
};

/// Reads `ue_receiver.pru_corrections` of the `ue_receiver` node `u` (the
/// caller checks u for unknown keys). `tdoa`: the receiver's range model.
PruCorrectionConfig parse_pru_corrections(const config::Node& u, bool tdoa);

enum class PruRefusal : uint8_t {
  None = 0,
  NonFinite,   // NaN / inf in a correction, its σ or the surveyed position
  BadSigma,    // σ <= 0
  UnknownGnb,  // not an announced gNB
  Future,      // stamped after the receiver's clock + max_future (or negative)
  Stale,       // older than max_age when applied
  TooLarge,    // |correction| > max_correction_m
  Count
};
const char* to_string(PruRefusal r);

class PruCorrectionTable {
 public:
  explicit PruCorrectionTable(PruCorrectionConfig cfg = {}) : cfg_(cfg) {}

  struct Refused {
    uint32_t gnb_id = 0;  // 0 with NonFinite: the set's surveyed position
    PruRefusal why = PruRefusal::None;
  };
  /// Takes a PRU's set (the newest per gNB is kept); `now_ns` the
  /// receiver's clock (< 0: not known yet, no future check but the sign);
  /// `known(gnb_id)`: an announced gNB. Returns what was refused.
  std::vector<Refused> update(const radio::PruCorrections& set, int64_t now_ns,
                              const std::function<bool(uint32_t)>& known);
  /// Applies the gNB's correction to a usable range measured at `now_ns`,
  /// with the UE near `p_ue` (its last fix). None: applied (range marked);
  /// otherwise the range is unchanged (no correction: also None, not marked).
  PruRefusal apply(RangeResult& r, int64_t now_ns, const Eigen::Vector3d& p_ue);

  bool empty() const { return gnbs_.empty(); }
  const PruCorrectionConfig& config() const { return cfg_; }
  const std::array<uint64_t, static_cast<std::size_t>(PruRefusal::Count)>& refusals() const { return refusals_; }
  uint64_t applied() const { return applied_; }
  /// σ of the decorrelation term at distance d (m).
  double decorrelation_sigma_m(double d_m) const;

 private:
  PruRefusal refuse(PruRefusal why) {
    ++refusals_[static_cast<std::size_t>(why)];
    return why;
  }
  PruCorrectionConfig cfg_;
  Eigen::Vector3d p_pru_ = Eigen::Vector3d::Zero();
  std::map<uint32_t, radio::GnbCorrection> gnbs_;
  std::array<uint64_t, static_cast<std::size_t>(PruRefusal::Count)> refusals_{};
  uint64_t applied_ = 0;
};

}  // namespace nr5g::ue_receiver
