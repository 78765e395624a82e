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
//
// The TR 38.901 world (channel.los_state, multipath.model: tdl,
// rssi_fast_fading; docs/radio.md): a spatially consistent LoS / NLoS state
// per link (Table 7.4.2-1, §7.6.3.3) and geometric blockers (the barn); NLoS
// links take the NLoS path loss and shadowing and a first-path excess delay;
// the taps a TDL profile (§7.7.2) scaled to the link's delay spread.
#pragma once

#include <complex>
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

/// One path of the channel of an observation: complex amplitude (√SNR per RE
/// units) and absolute delay (s).
struct ChannelTap {
  std::complex<double> a;
  double tau_s = 0.0;
};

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

  /// Deploys a positioning reference unit (docs/radio.md, "The PRU"): a
  /// second, static receiver whose antenna truly is at p_true. It hears the
  /// same PRS through the same world: the same per-gNB sync error and Tx TEG
  /// as the UE at the same instant, the LoS state, shadowing and delay-spread
  /// fields at its own position, its own Rx TEG (channel.pru) and clock (the
  /// ue_clock model), its own fading and noise draws. Its draws come from
  /// streams of their own: the UE's world is unchanged by it.
  void add_pru(uint32_t pru_id, const Eigen::Vector3d& p_true);
  bool has_pru() const { return pru_.has_value(); }
  /// The PRU's observations of the epoch just emulated for the UE (call
  /// epoch() first with the same index and stamp: the sync error is read,
  /// not advanced). Throws std::logic_error without a PRU or out of order.
  std::vector<radio::PrsObservation> pru_epoch(int64_t epoch_index, int64_t epoch_stamp_ns);
  /// The PRU's Rx TEG and clock (truth, for tests and results).
  double pru_rx_teg_s() const;
  const UeClock& pru_clock() const;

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
  /// The taps drawn by the last observe() (tests: the realised profile).
  const std::vector<ChannelTap>& last_taps() const { return taps_; }

 private:
  const std::vector<radio::PrsRe>& reference(std::size_t cell_index, uint32_t slot);
  double advance_sync(std::size_t cell_index, int64_t stamp_ns, uint64_t epoch_seed);
  /// TR 38.901 world: the link's state. nlos: NLoS with its statistics (by
  /// the LoS-state field, or a blocker); diffracted: blocked, but the
  /// blockers diffract (loss and excess path of the knife edges).
  struct LinkState {
    bool nlos = false;
    bool diffracted = false;
    double loss_db = 0.0, excess_m = 0.0;
  };
  LinkState state_38901(std::size_t cell_index, const Eigen::Vector3d& p_AinW, double d2d_m) const;
  /// The NLoS first-path excess delay of the link at p (s), spatially consistent.
  double excess_delay_s(std::size_t cell_index, const Eigen::Vector3d& p_AinW) const;
  /// The TDL delay spread of the link at p (s): fixed or from its lgDS field.
  double delay_spread_s(std::size_t cell_index, const Eigen::Vector3d& p_AinW, bool nlos) const;

  /// Who receives: the UE (salt 0: the streams as they always were) or the PRU.
  struct Receiver {
    double rx_teg_s = 0.0;
    const UeClock* clock = nullptr;
    uint64_t salt = 0;          ///< mixed into the per-(epoch, gNB) seed; 0: the UE's
    bool advances_sync = true;  ///< the UE advances the sync drift; the PRU reads it at the same stamp
  };
  std::optional<radio::PrsObservation> observe_by(std::size_t cell_index, int64_t epoch_index, int64_t epoch_stamp_ns,
                                                  const Eigen::Vector3d& p_AinW, const Receiver& rx);
  struct Pru {
    uint32_t id = 0;
    Eigen::Vector3d p_true = Eigen::Vector3d::Zero();
    double rx_teg_s = 0.0;
    UeClock clock;
  };
  std::optional<Pru> pru_;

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
  std::vector<ChannelTap> taps_;
  // TR 38.901 world, per cell (empty when off).
  std::vector<LosStateField> los_field_;
  std::vector<ShadowField> shadow_nlos_, excess_field_, ds_los_field_, ds_nlos_field_, k_field_;
  radio::LogNormalStats excess_, ds_los_, ds_nlos_;
  radio::KFactorStats k_stats_;
  std::vector<TdlTap> tdl_los_, tdl_nlos_, tdl_k_;  // scaled to DS = 1 s; tdl_k_: the link's K
};

}  // namespace nr5g::gnb_emulator
