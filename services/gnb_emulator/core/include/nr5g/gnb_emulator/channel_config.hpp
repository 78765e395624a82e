// The scenario's `channel:` section: how the emulator turns a transmitted PRS
// into what the UE antenna receives (docs/radio.md, "Signal model").
#pragma once

#include <cstdint>
#include <vector>

#include "nr5g/common/config.hpp"
#include "nr5g/gnb_emulator/timing_errors.hpp"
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
};

/// Reads `channel:` from the scenario root and calls check_unknown() on it.
ChannelConfig parse_channel(const config::Node& root);

}  // namespace nr5g::gnb_emulator
