// UE receiver core (the paper's UEB, §3.2): per gNB observation -> range
// (ToA estimate, SNR, σ), per epoch -> position fix (LS or GA), with input
// validation that never throws on bad data: every rejection carries a reason
// the service counts in nr5g/status.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "nr5g/common/config.hpp"
#include "nr5g/radio/bounds.hpp"
#include "nr5g/radio/cells.hpp"
#include "nr5g/radio/observation.hpp"
#include "nr5g/ue_receiver/genetic_fix.hpp"
#include "nr5g/ue_receiver/position_fix.hpp"
#include "nr5g/ue_receiver/toa_estimator.hpp"
#include "nr5g/ue_receiver/ue_receiver_config.hpp"

namespace nr5g::ue_receiver {

enum class RejectReason : uint8_t {
  None = 0,
  NonFinite,      // NaN/inf in REs, ToA, σ or RSSI
  Stale,          // older than gate.max_age
  Duplicate,      // not newer than the last accepted sample of that gNB
  Future,         // later than now + gate.max_future
  UnknownGnb,     // not in the cell table
  BadLayout,      // RE count does not match the cell's PRS resource
  LowSnr,         // estimated output SNR below toa.min_snr_db (no detection)
  TooFewGnbs,     // fewer than min_gnbs usable ranges in the epoch
  SolverFailed,   // the solver returned no usable solution
  EpochMismatch,  // the epoch index disagrees with the stamp (ReceiverNode: index x period is the epoch's stamp)
  Count
};
const char* to_string(RejectReason r);

/// One gNB's range for the epoch (or why there is none).
struct RangeResult {
  RejectReason reason = RejectReason::None;
  uint32_t gnb_id = 0;
  int64_t stamp_ns = 0;
  double toa_s = std::numeric_limits<double>::quiet_NaN();
  double range_m = std::numeric_limits<double>::quiet_NaN();  // c·ToA
  double sigma_m = std::numeric_limits<double>::quiet_NaN();
  double range_crlb_m = std::numeric_limits<double>::quiet_NaN();
  double snr_out_db = std::numeric_limits<double>::quiet_NaN();
  double rssi_dbm = std::numeric_limits<double>::quiet_NaN();  // passed on
  NlosEvidence evidence;  // from the delay profile (first_path method, usable ranges)
  double nlos_score = std::numeric_limits<double>::quiet_NaN();  // the detector's, [0, 1]; NaN: none
  bool nlos_flag = false;                                        // nlos_score >= nlos.flag_threshold
  // A PRU's correction (pru_corrections.hpp): subtracted from range_m, its
  // variance and the age / decorrelation terms added to sigma_m.
  bool pru_corrected = false;
  double pru_correction_m = std::numeric_limits<double>::quiet_NaN();
};

struct FixResult {
  RejectReason reason = RejectReason::None;  // None: `fix` is valid
  int64_t stamp_ns = 0;
  MlatSolution fix;
  std::vector<RangeResult> ranges;  // all of the epoch, usable and rejected
  radio::GeometryBound bound;       // PEB at the fix with the ranges' CRLBs
};

class UeReceiver {
 public:
  UeReceiver(radio::RadioConfig radio, std::vector<radio::CellConfig> cells, UeReceiverConfig cfg);

  /// Replaces the cell table (from nr5g/cell_info).
  void set_cells(std::vector<radio::CellConfig> cells);

  /// Validates and measures one observation. `now_ns` is the receiver's clock.
  RangeResult measure(const radio::PrsObservation& obs, int64_t now_ns);
  /// Fix from the usable ranges (one per gNB, the newest) of an epoch.
  FixResult solve(int64_t epoch_stamp_ns, std::vector<RangeResult> ranges);
  /// measure() every observation, then solve().
  FixResult process_epoch(const std::vector<radio::PrsObservation>& obs, int64_t now_ns, int64_t epoch_stamp_ns);

  /// Rejections so far, indexed by RejectReason.
  const std::array<uint64_t, static_cast<std::size_t>(RejectReason::Count)>& rejects() const { return rejects_; }
  const UeReceiverConfig& config() const { return cfg_; }
  std::optional<Eigen::Vector3d> last_fix() const { return last_fix_; }

 private:
  RangeResult reject(RangeResult r, RejectReason why);
  const std::vector<radio::PrsRe>& reference(const radio::CellConfig& cell, uint32_t slot);
  Eigen::Vector3d centre() const;

  radio::RadioConfig radio_;
  std::map<uint32_t, radio::CellConfig> cells_;
  UeReceiverConfig cfg_;
  ToaEstimator toa_;
  std::mt19937_64 rng_;
  std::map<uint32_t, int64_t> last_stamp_ns_;
  std::map<std::pair<uint32_t, uint32_t>, std::vector<radio::PrsRe>> refs_;
  std::optional<Eigen::Vector3d> last_fix_;
  double last_clock_bias_m_ = 0.0;
  std::array<uint64_t, static_cast<std::size_t>(RejectReason::Count)> rejects_{};
};

}  // namespace nr5g::ue_receiver
