// One epoch of UE measurements: ue_receiver's output and the radio input of
// factor_graph (ranges, tight coupling) and rem_mapper (RSSI). The DDS
// message nr5g/ue_measurements carries the same fields (radio_msg converts).
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

namespace nr5g::radio {

/// Bits of GnbMeasurement::flags (the values of the IDL's MEAS_* constants).
enum MeasurementFlag : uint32_t {
  kMeasValid = 1,          ///< the measurement passed every check
  kMeasRangeValid = 2,     ///< range_m / range_sigma_m are usable
  kMeasRssiValid = 4,      ///< rssi_dbm is usable
  kMeasLowSnr = 8,         ///< rejected for a low SNR
  kMeasNlos = 16,          ///< the receiver's NLoS detector flags the range (nlos_score >= its threshold)
  kMeasPruCorrected = 32,  ///< a PRU's correction was applied (range_m corrected, σ includes its terms)
};

struct GnbMeasurement {
  uint32_t gnb_id = 0;
  double range_m = std::numeric_limits<double>::quiet_NaN();  ///< c·ToA (a pseudo-range in TDoA mode)
  double range_sigma_m = std::numeric_limits<double>::quiet_NaN();
  double rssi_dbm = std::numeric_limits<double>::quiet_NaN();
  double snr_db = std::numeric_limits<double>::quiet_NaN();        ///< estimated output SNR
  double range_crlb_m = std::numeric_limits<double>::quiet_NaN();  ///< ranging bound at that SNR
  uint32_t flags = 0;
  uint8_t reject_reason = 0;  ///< 0: usable; else ue_receiver's RejectReason
  // NLoS evidence from the delay profile (docs/radio.md, "NLoS evidence"):
  // NaN when the receiver has none (rejected range, whole-sample ToA,
  // measurement-level emulation).
  double first_path_rel_db = std::numeric_limits<double>::quiet_NaN();   ///< first over strongest path, dB <= 0
  double strongest_delay_s = std::numeric_limits<double>::quiet_NaN();   ///< strongest after first path, s >= 0
  double rms_delay_spread_s = std::numeric_limits<double>::quiet_NaN();  ///< of the power-delay profile, s
  double cir_kurtosis = std::numeric_limits<double>::quiet_NaN();        ///< of the CIR magnitude
  double nlos_score = std::numeric_limits<double>::quiet_NaN();          ///< the detector's, [0, 1]
  double pru_correction_m = std::numeric_limits<double>::quiet_NaN();    ///< subtracted (kMeasPruCorrected), else NaN
};

struct MeasurementEpoch {
  int64_t stamp_ns = 0;  ///< the epoch's stamp (network time)
  uint64_t epoch = 0;    ///< the PRS epoch index
  std::vector<GnbMeasurement> gnbs;
};

}  // namespace nr5g::radio
