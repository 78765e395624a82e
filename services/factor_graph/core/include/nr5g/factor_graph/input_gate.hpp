// The smoother's input gate: every sample is checked on its own merits
// (nav::invalid) and against its stream's stamp order (nav::StampOrder)
// before anything buffers it; what is dropped is counted with its reason.
// The smoother's counters live here, and its other pieces count into them
// through a reference, so counters() is one object whoever counted.
// Design: docs/estimation.md ("Fixed-lag smoother", "Input validation").
#pragma once

#include <optional>

#include "nr5g/common/time.hpp"
#include "nr5g/factor_graph/smoother_config.hpp"
#include "nr5g/nav/samples.hpp"
#include "nr5g/nav/validate.hpp"

namespace nr5g::factor_graph {

/// A radio epoch as the gate admits it, waiting for the IMU to reach its
/// stamp: the valid ranges of an epoch (tight coupling) or a fix (loose).
struct RadioEpoch {
  time::Ns stamp_ns = 0;
  bool is_range = true;
  RangeEpoch epoch;
  PositionFix fix;
};

class InputGate {
 public:
  /// `cfg` must outlive the gate (the smoother owns both).
  explicit InputGate(const SmootherConfig& cfg) : cfg_(cfg) {}

  /// True when the sample is to be used: valid and newer than the last one
  /// (a gap over max_imu_gap_s is counted ImuGap, not refused).
  bool admit_imu(const nav::ImuSample& imu);
  bool admit_odom(const nav::OdomSample& odom);
  /// The epoch's valid ranges, when there are enough (nothing in loose
  /// coupling); the epoch's stamp is taken only then.
  std::optional<RadioEpoch> admit_range_epoch(const RangeEpoch& epoch);
  /// The fix (nothing in tight coupling).
  std::optional<RadioEpoch> admit_position_fix(const PositionFix& fix);
  bool admit_rssi_pose(const PositionFix& pose);

  /// The stamp of the last admitted IMU sample (-1: none yet).
  time::Ns last_imu_ns() const { return last_imu_ns_; }
  Counters& counters() { return counters_; }
  const Counters& counters() const { return counters_; }

 private:
  const SmootherConfig& cfg_;
  Counters counters_;
  time::Ns last_imu_ns_ = -1;
  nav::StampOrder odom_order_, range_order_, fix_order_, rssi_order_;
};

}  // namespace nr5g::factor_graph
