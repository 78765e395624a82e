#include "nr5g/factor_graph/smoother.hpp"

#include <algorithm>
#include <chrono>
#include <optional>
#include <utility>

#include "nr5g/factor_graph/keyframe_window.hpp"

namespace nr5g::factor_graph {

FixedLagSmoother::FixedLagSmoother(const SmootherConfig& cfg)
    : cfg_(cfg),
      gate_(cfg_),
      init_(cfg_, gate_.counters()),
      window_(std::make_unique<KeyframeWindow>(cfg_, gate_.counters())),
      output_(cfg_) {}

FixedLagSmoother::~FixedLagSmoother() = default;

std::size_t FixedLagSmoother::window_size() const { return window_->size(); }

// ---------------------------------------------------------------- inputs

void FixedLagSmoother::add_imu(const nav::ImuSample& imu) {
  if (!gate_.admit_imu(imu)) return;
  imu_.push(imu);
  if (!initialised_) {
    init_.add_imu(imu);
    imu_.keep_newest(2000);  // 10 s at 200 Hz: the first keyframe needs only the samples since its epoch
  } else {
    output_.propagate(imu);
  }
  process_pending();
  // Coasting: no radio has arrived for coast_after_s of IMU time ->
  // keyframes on IMU and odometry alone (OutputPropagator::radio_silent).
  if (initialised_ && !window_->empty() && output_.radio_silent(imu.stamp_ns) &&
      time::to_sec(imu.stamp_ns - window_->newest_stamp()) >= cfg_.coast_keyframe_period_s) {
    add_keyframe(imu.stamp_ns, nullptr);
  }
}

void FixedLagSmoother::add_odom(const nav::OdomSample& odom) {
  if (!gate_.admit_odom(odom)) return;
  window_->add_odom(odom);
  if (!initialised_) init_.add_odom(odom);
}

void FixedLagSmoother::add_range_epoch(const RangeEpoch& epoch) {
  std::optional<RadioEpoch> r = gate_.admit_range_epoch(epoch);
  if (!r) return;
  pending_.push_back(std::move(*r));
  process_pending();
}

void FixedLagSmoother::add_position_fix(const PositionFix& fix) {
  std::optional<RadioEpoch> r = gate_.admit_position_fix(fix);
  if (!r) return;
  pending_.push_back(std::move(*r));
  process_pending();
}

void FixedLagSmoother::add_rssi_pose(const PositionFix& pose) {
  if (gate_.admit_rssi_pose(pose)) window_->add_rssi_pose(pose);
}

// ---------------------------------------------------------------- radio epochs

void FixedLagSmoother::process_pending() {
  // A radio epoch is used once the IMU has reached its stamp (the
  // preintegration up to it must be complete).
  while (!pending_.empty() && gate_.last_imu_ns() >= pending_.front().stamp_ns) {
    const RadioEpoch r = std::move(pending_.front());
    pending_.pop_front();
    process_radio(r);
  }
}

void FixedLagSmoother::process_radio(const RadioEpoch& r) {
  output_.note_radio(r.stamp_ns, std::max(r.stamp_ns, gate_.last_imu_ns()));
  if (!initialised_) {
    if (const std::optional<FirstKeyframe> first = init_.add_radio(r)) start(*first, r);
    return;
  }
  add_keyframe(r.stamp_ns, &r);
}

void FixedLagSmoother::start(const FirstKeyframe& first, const RadioEpoch& r) {
  window_->start(first, r, output_.covariance());
  initialised_ = true;
  solve_and_publish(r.stamp_ns);
}

void FixedLagSmoother::add_keyframe(time::Ns t, const RadioEpoch* r) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!window_->add_keyframe(t, r, imu_, output_.covariance())) return;
  while (static_cast<int>(window_->size()) > cfg_.window_size) history_.add(window_->marginalize_oldest());
  solve_and_publish(t);
  stats_.total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  // Drop IMU samples no longer needed (keep one at or before the newest keyframe).
  imu_.drop_before(t);
}

void FixedLagSmoother::solve_and_publish(time::Ns t) {
  window_->solve(output_.covariance(), stats_);
  const KeyframeState kn = window_->newest();
  output_.reset(t, kn.x, kn.cov, imu_);
}

// ---------------------------------------------------------------- outputs

PoseWithCov FixedLagSmoother::latest() const {
  if (!initialised_) {
    PoseWithCov out = init_.state();
    out.valid = false;
    return out;
  }
  return output_.pose();
}

std::vector<SmoothedPose> FixedLagSmoother::history() const { return history_.with(window_->states()); }

bool FixedLagSmoother::write_tum(const std::string& path) const { return history_.write_tum(path, window_->states()); }

}  // namespace nr5g::factor_graph
