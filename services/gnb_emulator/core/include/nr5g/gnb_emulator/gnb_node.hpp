// The gnb_emulator node: the network, for the DDS shell and the batch
// runner alike. It announces its cells (nr5g/cell_info) and, driven by the
// ground truth, hands out each PRS epoch whose stamp the truth has passed:
// the true antenna pose and every gNB's observation at the UE (nr5g/prs;
// none for a gNB in outage), with the epoch's ranging and position bounds.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "nr5g/gnb_emulator/epoch_scheduler.hpp"
#include "nr5g/gnb_emulator/gnb_emulator.hpp"

namespace nr5g::gnb_emulator {

struct NetworkEpoch {
  EpochPose pose;  ///< where the UE antenna truly was
  std::vector<radio::PrsObservation> observations;
  EpochBound bound;  ///< bound.csv's row
  /// The PRU's observations (nr5g/prs under the PRU's id), on every
  /// every_n_epochs-th epoch when a PRU is deployed; empty otherwise.
  std::vector<radio::PrsObservation> pru_observations;
  /// Truth for results: per cell (cells() order) the sync error + Tx TEG at
  /// the epoch's slot (s), what a PRU's corrections estimate (up to a common term).
  std::vector<double> sync_tx_s;
};

/// The PRU's true antenna position: surveyed + N(0, σ_h²) per horizontal
/// axis and N(0, σ_v²) vertically (channel.pru.survey_error), from `seed`.
Eigen::Vector3d pru_true_position(const PruSite& site, const PruTruthConfig& truth, uint64_t seed);

class GnbNode {
 public:
  struct Sink {
    std::function<void(const NetworkEpoch&)> epoch;
  };

  GnbNode(const radio::RadioConfig& radio, const std::vector<radio::CellConfig>& cells, const ChannelConfig& channel,
          const Eigen::Vector3d& p_AinB, Sink sink, std::optional<PruSite> pru = std::nullopt);

  /// The cells the network announces (each with their number, cells().size()):
  /// the surveyed positions (channel.survey_error), not the truth.
  const std::vector<radio::CellConfig>& cells() const { return announced_; }
  /// Where the gNBs truly are (the emulator's and the bound's).
  const std::vector<radio::CellConfig>& true_cells() const { return cells_; }
  int64_t epoch_period_ns() const { return emulator_.epoch_period_ns(); }
  /// One ground-truth sample: every epoch up to its stamp is handed out.
  void ground_truth(const BasePose& pose);
  uint64_t epochs() const { return epochs_; }
  const std::optional<PruSite>& pru() const { return pru_; }
  /// Where the PRU's antenna truly is (its survey error applied); needs a PRU.
  const Eigen::Vector3d& pru_true_position() const { return pru_true_; }
  const GnbEmulator& emulator() const { return emulator_; }

 private:
  std::vector<radio::CellConfig> cells_, announced_;
  GnbEmulator emulator_;
  EpochScheduler scheduler_;
  Sink sink_;
  std::optional<PruSite> pru_;
  Eigen::Vector3d pru_true_ = Eigen::Vector3d::Zero();
  uint64_t epochs_ = 0;
};

}  // namespace nr5g::gnb_emulator
