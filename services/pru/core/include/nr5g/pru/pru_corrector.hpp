// The PRU's corrections (docs/radio.md, "The PRU"): a receiver at a surveyed
// point measures its PRS with the ue_receiver core and turns each gNB's
// residual into a correction
//
//   z_g = ρ_g − ‖p_surveyed − p_g,announced‖ − κ,
//
// ρ_g its measured (pseudo-)range, κ the PRU's own common term of the epoch
// (its clock and Rx TEG: the weighted mean over the used gNBs of
// z_g + κ − ĉ_g⁻, after a median for the gate), so the corrections are
// relative: defined up to one term common to every gNB, which a TDoA
// receiver's clock bias absorbs (a ToA receiver cannot use them as they are).
// Each gNB's correction is filtered over time by a two-state Kalman filter,
// c = b + x: b a constant (prior σ initial_sigma_m), x a Gauss-Markov drift
// (σ drift_sigma_m, τ drift_time_constant_s). A range is not used when the
// NLoS detector scores it at or above gate.max_nlos_score, or when its
// innovation exceeds gate.innovation_sigmas σ; an epoch with fewer than
// gate.min_gnbs usable ranges updates nothing (κ unknown).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nr5g/pru/pru_config.hpp"
#include "nr5g/radio/cells.hpp"
#include "nr5g/radio/observation.hpp"
#include "nr5g/radio/pru_corrections.hpp"
#include "nr5g/ue_receiver/ue_receiver.hpp"

namespace nr5g::pru {

/// Why a gNB's range did not update its correction.
enum class PruReject : uint8_t {
  None = 0,
  Receiver,    // the ue_receiver core rejected the observation (its reason in `receiver`)
  Nlos,        // the NLoS detector's score >= gate.max_nlos_score
  Innovation,  // |innovation| > gate.innovation_sigmas σ
  TooFewGnbs,  // the epoch had fewer than gate.min_gnbs usable ranges
  Count
};
const char* to_string(PruReject r);

struct PruRangeUse {
  uint32_t gnb_id = 0;
  PruReject reason = PruReject::None;
  ue_receiver::RejectReason receiver = ue_receiver::RejectReason::None;
  double z_m = 0.0;           ///< the residual before the common term is removed (ρ − geometric), m
  double innovation_m = 0.0;  ///< z − κ − ĉ⁻ (when the range was measured)
  double nlos_score = 0.0;
};

struct PruEpochResult {
  int64_t stamp_ns = 0;
  bool updated = false;   ///< the filters took this epoch
  double common_m = 0.0;  ///< κ of the epoch (when updated)
  std::vector<PruRangeUse> ranges;
  radio::PruCorrections corrections;  ///< every gNB with a correction so far, after this epoch
};

class PruCorrector {
 public:
  /// `rx`: the receiver settings (the PRU measures as a UE does; its
  /// initial position is replaced by the surveyed one).
  PruCorrector(const radio::RadioConfig& radio, const ue_receiver::UeReceiverConfig& rx, const PruConfig& cfg);

  /// The announced cells (nr5g/cell_info).
  void set_cells(const std::vector<radio::CellConfig>& cells);

  /// One PRU epoch: its observations (one per gNB heard), measured at the
  /// epoch stamp. Observations of unknown gNBs or bad data are rejected by
  /// the receiver core, with its reason.
  PruEpochResult epoch(int64_t epoch_stamp_ns, const std::vector<radio::PrsObservation>& obs);

  /// The current corrections (as published after the last epoch).
  radio::PruCorrections corrections(int64_t stamp_ns) const;
  const std::array<uint64_t, static_cast<std::size_t>(PruReject::Count)>& rejects() const { return rejects_; }
  const PruConfig& config() const { return cfg_; }

 private:
  struct Filter {
    Eigen::Vector2d x = Eigen::Vector2d::Zero();  // [b, drift]
    Eigen::Matrix2d p = Eigen::Matrix2d::Zero();
    int64_t stamp_ns = 0;  // of the last update
    int64_t time_ns = 0;   // the filter's time (predicted to)
    uint32_t epochs = 0;
  };
  Filter& filter(uint32_t gnb_id, int64_t stamp_ns);
  void predict(Filter& f, int64_t stamp_ns) const;

  PruConfig cfg_;
  ue_receiver::UeReceiver receiver_;
  std::map<uint32_t, radio::CellConfig> cells_;
  std::map<uint32_t, Filter> filters_;
  std::array<uint64_t, static_cast<std::size_t>(PruReject::Count)> rejects_{};
};

}  // namespace nr5g::pru
