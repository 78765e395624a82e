// The scenario's `channel:` section: how the emulator turns a transmitted PRS
// into what the UE antenna receives (docs/radio.md, "Signal model").
#pragma once

#include <cstdint>
#include <vector>

#include "nr5g/common/config.hpp"
#include "nr5g/gnb_emulator/los_model.hpp"
#include "nr5g/gnb_emulator/tdl.hpp"
#include "nr5g/gnb_emulator/timing_errors.hpp"
#include "nr5g/radio/large_scale.hpp"
#include "nr5g/radio/path_loss.hpp"

namespace nr5g::gnb_emulator {

enum class EmulationMode {
  Waveform,     // frequency-domain PRS REs through the channel, plus noise
  Measurement,  // ToA drawn with σ from the single-path bound, RSSI: for large sweeps
};

/// A diffuse tap after the first path: excess delay and mean power relative to
/// the first path; Rayleigh-faded, independently per epoch.
struct MultipathTap {
  double delay_ns = 0.0;
  double power_db = 0.0;
};

/// An axis-aligned area in W where the direct path of the listed gNBs (all
/// when empty) is blocked: the first arrival is late by excess_delay_ns and
/// attenuated by extra_loss_db.
struct NlosZone {
  double x_lo_m = 0, x_hi_m = 0, y_lo_m = 0, y_hi_m = 0;
  std::vector<uint32_t> gnb_ids;
  double excess_delay_ns = 0.0;
  double extra_loss_db = 0.0;
};

/// No PRS or RSSI from the listed gNBs (all when empty) for [start, start + duration).
struct Outage {
  double start_s = 0.0;
  double duration_s = 0.0;
  std::vector<uint32_t> gnb_ids;
};

/// The spatially consistent LoS / NLoS state per link of the TR 38.901 world
/// (docs/radio.md, "A TR 38.901 world"). An NLoS link takes the environment's
/// NLoS path loss and shadowing and a first-path excess delay.
struct LosStateConfig {
  bool enabled = false;
  bool stochastic = true;         // Pr_LoS of Table 7.4.2-1; false: LoS unless a blocker cuts the ray
  double correlation_m = 0.0;     // <= 0: Table 7.6.3.1-2 (RMa 60 m, UMa 50 m)
  int sinusoids = 64;             // of every spatially consistent field below
  double barn_height_m = 0.0;     // > 0: the world's barn (world.barn_x_m, barn_y_m) is a blocker
  std::vector<Blocker> blockers;  // the barn (when on) and channel.los_state.blockers
  // true: a blocked link with the antenna outside the blocker (and LoS by its
  // field) keeps the LoS statistics and takes the knife-edge diffraction loss
  // and excess path of the blocker's least-loss edge instead (ITU-R P.526).
  bool blockers_diffract = false;
  // NLoS first-path excess delay: log10(Δτ/1 s) ~ N(mu, sigma), spatially
  // correlated. Defaults (mu >= 0, sigma < 0, correlation <= 0): the NLoS lgDS
  // of Table 7.5-6 and its DS correlation distance.
  double excess_lg_mu = 0.0;
  double excess_lg_sigma = -1.0;
  double excess_correlation_m = 0.0;
};

enum class MultipathModel {
  Taps,  // the hand-written multipath.taps list
  Tdl,   // TR 38.901 §7.7.2 TDL profiles scaled to the delay spread
};

struct TdlConfig {
  TdlProfile los_profile = TdlProfile::D;   // LoS links: TDL-D or TDL-E
  TdlProfile nlos_profile = TdlProfile::A;  // NLoS links: TDL-A, B or C
  double delay_spread_ns = 0.0;             // <= 0: drawn per link from lgDS (Table 7.5-6), spatially consistent
  double k_factor_db = -100.0;              // <= -50: the profile's K1 (TDL-D 13.3 dB, TDL-E 22 dB)
  bool k_factor_from_table = false;         // the channel K per link from Table 7.5-6, spatially consistent
};

struct ChannelConfig {
  EmulationMode mode = EmulationMode::Waveform;
  uint64_t seed = 1;
  radio::PathLossModel path_loss = radio::PathLossModel::Eq13;
  radio::RmaEnvironment rma;
  bool shadowing = false;
  double shadow_sigma_db = 0.0;       // <= 0: the model's σ (TR 38.901)
  double shadow_correlation_m = 0.0;  // <= 0: the model's decorrelation distance
  int shadow_sinusoids = 64;
  std::vector<MultipathTap> taps;
  double sync_static_sigma_ns = 0.0;  // per gNB constant offset, drawn once
  double sync_drift_sigma_ns = 0.0;   // stationary σ of a Gauss-Markov drift
  double sync_drift_time_constant_s = 60.0;
  std::vector<NlosZone> nlos_zones;
  std::vector<Outage> outages;
  double rssi_noise_db = 0.0;  // Gaussian RSSI measurement noise (stated per scenario)
  TimingConfig timing;         // UE clock, TEGs, slot geometry, survey error
  PruTruthConfig pru;          // the PRU's survey error and Rx TEG (used only when a PRU is deployed)
  // TR 38.901 world (all off by default).
  radio::Environment environment = radio::Environment::Rma;  // statistics of the tables
  LosStateConfig los_state;
  MultipathModel multipath = MultipathModel::Taps;
  TdlConfig tdl;
  bool rssi_fast_fading = false;  // RSSI from the epoch's faded taps, not their mean power
};

/// Reads `channel:` from the scenario root and calls check_unknown() on it.
ChannelConfig parse_channel(const config::Node& root);

/// The statistics of the first-path excess delay of a stochastic NLoS link
/// (the environment's NLoS lgDS, overridden by `los_state.excess_delay`):
/// excess = 10^(mu_lg + sigma_lg z), z a unit field correlated over
/// correlation_m. The emulator draws from it; the PCRB bounds with it.
radio::LogNormalStats nlos_excess_stats(const ChannelConfig& channel, double carrier_hz);

}  // namespace nr5g::gnb_emulator
