// gNB emulator core: per PRS epoch and per gNB (the others muted in its slot,
// as in the paper, §4) the PRS resource received at the UE antenna, in the
// frequency domain, and the CSI-RS RSSI. No DDS here; the service publishes.
//
//   Y_k = H(f_k)·r_k + n_k,   H(f) = Σ_p a_p·exp(−j2π f τ_p),   n_k ~ CN(0, 1)
//
// τ_1 = d/c + sync error (+ NLoS excess) + Tx/Rx TEGs + the UE clock
// (timing_errors.hpp); |a_1|² = SNR per RE from the link
// budget (path loss, shadowing, NLoS loss); taps p > 1 Rayleigh with the
// configured relative power and excess delay. f_k = k·Δf, k the subcarrier
// index in the PRS allocation (the carrier phase is absorbed in a_p).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "nr5g/gnb_emulator/channel_config.hpp"
#include "nr5g/gnb_emulator/shadow_field.hpp"
#include "nr5g/radio/cells.hpp"
#include "nr5g/radio/observation.hpp"

namespace nr5g::gnb_emulator {

class GnbEmulator {
 public:
  GnbEmulator(radio::RadioConfig radio, std::vector<radio::CellConfig> cells, ChannelConfig channel);

  /// Observations of every gNB not in outage for the epoch starting at
  /// `epoch_stamp_ns`, with the UE antenna at p_AinW (the caller adds the
  /// lever arm to the base pose). `p_AinW_slot`, when given, holds the
  /// antenna position at each cell's own slot stamp (slot_geometry: slot,
  /// in cells() order); without it one position serves all slots.
  /// Deterministic: the randomness of (epoch_index, gNB) depends on the seed
  /// only, not on the call order (except the sync drift and the UE clock,
  /// Markov processes advanced in time order).
  std::vector<radio::PrsObservation> epoch(int64_t epoch_index, int64_t epoch_stamp_ns, const Eigen::Vector3d& p_AinW,
                                           const std::vector<Eigen::Vector3d>* p_AinW_slot = nullptr);
  /// One gNB; empty during its outage.
  std::optional<radio::PrsObservation> observe(std::size_t cell_index, int64_t epoch_index, int64_t epoch_stamp_ns,
                                               const Eigen::Vector3d& p_AinW);

  int64_t epoch_period_ns() const;
  const std::vector<radio::CellConfig>& cells() const { return cells_; }
  const radio::RadioConfig& radio() const { return radio_; }
  const ChannelConfig& channel() const { return channel_; }
  /// Current synchronisation error of a cell (s), for tests and results.
  double sync_error_s(std::size_t cell_index) const;
  /// The static Tx TEG of a cell and the UE's Rx TEG (s).
  double tx_teg_s(std::size_t cell_index) const { return tx_teg_s_.at(cell_index); }
  double rx_teg_s() const { return rx_teg_s_; }
  const UeClock& ue_clock() const { return ue_clock_; }

 private:
  const std::vector<radio::PrsRe>& reference(std::size_t cell_index, uint32_t slot);
  double advance_sync(std::size_t cell_index, int64_t stamp_ns, uint64_t epoch_seed);

  radio::RadioConfig radio_;
  std::vector<radio::CellConfig> cells_;
  ChannelConfig channel_;
  double beta_hz_ = 0.0;
  std::vector<ShadowField> shadow_;
  std::vector<double> sync_static_s_, sync_drift_s_;
  std::vector<int64_t> sync_last_ns_;
  std::vector<double> tx_teg_s_;
  double rx_teg_s_ = 0.0;
  UeClock ue_clock_;
  std::map<std::pair<std::size_t, uint32_t>, std::vector<radio::PrsRe>> refs_;
};

}  // namespace nr5g::gnb_emulator
