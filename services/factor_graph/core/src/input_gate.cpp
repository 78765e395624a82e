#include "nr5g/factor_graph/input_gate.hpp"

namespace nr5g::factor_graph {

using nav::Reason;
using nav::Stream;

bool InputGate::admit_imu(const nav::ImuSample& imu) {
  if (const auto why = nav::invalid(imu)) {
    counters_.count(Stream::Imu, *why);
    return false;
  }
  if (last_imu_ns_ >= 0 && imu.stamp_ns <= last_imu_ns_) {
    counters_.count(Stream::Imu, Reason::OutOfOrder);
    return false;
  }
  if (last_imu_ns_ >= 0 && time::to_sec(imu.stamp_ns - last_imu_ns_) > cfg_.max_imu_gap_s)
    counters_.count(Stream::Imu, Reason::ImuGap);
  counters_.accept(Stream::Imu);
  last_imu_ns_ = imu.stamp_ns;
  return true;
}

bool InputGate::admit_odom(const nav::OdomSample& odom) {
  if (const auto why = nav::invalid(odom)) {
    counters_.count(Stream::Odom, *why);
    return false;
  }
  if (!odom_order_.admit(odom.stamp_ns)) {
    counters_.count(Stream::Odom, Reason::OutOfOrder);
    return false;
  }
  counters_.accept(Stream::Odom);
  return true;
}

std::optional<RadioEpoch> InputGate::admit_range_epoch(const RangeEpoch& epoch_in) {
  if (cfg_.coupling != Coupling::Tight) return std::nullopt;
  if (!range_order_.newer(epoch_in.stamp_ns)) {
    counters_.count(Stream::Range, Reason::OutOfOrder);
    return std::nullopt;
  }
  RadioEpoch r;
  r.stamp_ns = epoch_in.stamp_ns;
  r.is_range = true;
  r.epoch.stamp_ns = epoch_in.stamp_ns;
  r.epoch.tdoa = epoch_in.tdoa;
  for (const auto& m : epoch_in.ranges) {
    if (const auto why = nav::invalid(m)) {
      counters_.count(Stream::Range, *why);
      continue;
    }
    r.epoch.ranges.push_back(m);
  }
  if (r.epoch.ranges.size() < (r.epoch.tdoa ? 2u : 1u)) {
    counters_.count(Stream::Range, Reason::TooFewRanges);
    return std::nullopt;
  }
  range_order_.admit(epoch_in.stamp_ns);  // only an epoch with enough ranges takes the slot
  return r;
}

std::optional<RadioEpoch> InputGate::admit_position_fix(const PositionFix& fix) {
  if (cfg_.coupling != Coupling::Loose) return std::nullopt;
  if (const auto why = nav::invalid(fix, fix.planar)) {
    counters_.count(Stream::Fix, *why);
    return std::nullopt;
  }
  if (!fix_order_.admit(fix.stamp_ns)) {
    counters_.count(Stream::Fix, Reason::OutOfOrder);
    return std::nullopt;
  }
  RadioEpoch r;
  r.stamp_ns = fix.stamp_ns;
  r.is_range = false;
  r.fix = fix;
  return r;
}

bool InputGate::admit_rssi_pose(const PositionFix& pose) {
  if (const auto why = nav::invalid(pose, pose.planar)) {
    counters_.count(Stream::RssiPose, *why);
    return false;
  }
  if (!rssi_order_.admit(pose.stamp_ns)) {
    counters_.count(Stream::RssiPose, Reason::OutOfOrder);
    return false;
  }
  return true;
}

}  // namespace nr5g::factor_graph
