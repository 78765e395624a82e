// What the UE antenna receives from one gNB in one PRS epoch: the output of
// gnb_emulator's core, the input of ue_receiver's core (the DDS message
// nr5g/prs_observation carries the same fields).
#pragma once

#include <complex>
#include <cstdint>
#include <limits>
#include <vector>

namespace nr5g::radio {

enum class ObservationKind : uint8_t {
  Waveform = 0,     // `res` holds the received PRS REs
  Measurement = 1,  // measurement-level mode: `toa_s`/`toa_sigma_s` instead of REs
};

struct PrsObservation {
  uint32_t gnb_id = 0;
  int64_t epoch_index = 0;
  int64_t stamp_ns = 0;  // start of this gNB's PRS slot
  uint32_t slot = 0;     // n_s,f used for c_init
  ObservationKind kind = ObservationKind::Waveform;
  /// Received REs Y_k = H(f_k)·r_k + n_k, in the order of prs_resource_elements()
  /// (symbol-major, then ascending subcarrier). Scaled so that the noise
  /// variance per RE is 1 (noise power per RE = noise_per_re_dbm).
  std::vector<std::complex<float>> res;
  double noise_per_re_dbm = 0.0;
  double toa_s = std::numeric_limits<double>::quiet_NaN();        // Measurement kind
  double toa_sigma_s = std::numeric_limits<double>::quiet_NaN();  // Measurement kind
  double rssi_dbm = std::numeric_limits<double>::quiet_NaN();     // CSI-RS RSSI (noisy)

  /// Ground truth for tests and evaluation; the receiver never reads it.
  struct Truth {
    double range_m = 0.0;  // geometric 3D distance antenna-antenna
    double toa_s = 0.0;    // first-path delay incl. sync error and NLoS excess
    double sync_error_s = 0.0;
    double ue_clock_s = 0.0;  // the UE clock against network time at the slot
    double teg_s = 0.0;       // the gNB's Tx TEG + the UE's Rx TEG
    double path_loss_db = 0.0;
    double shadow_db = 0.0;
    double snr_re_db = 0.0;
    double snr_out_db = 0.0;    // after combining all PRS REs
    double range_crlb_m = 0.0;  // single-path bound at snr_out
    bool nlos = false;
    double nlos_excess_s = 0.0;  // the drawn (log-normal) first-path excess of a stochastic NLoS link, else 0
  } truth;
};

}  // namespace nr5g::radio
