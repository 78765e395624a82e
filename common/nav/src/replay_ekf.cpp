#include "nr5g/nav/replay_ekf.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

namespace nr5g::nav {
namespace {

constexpr time::Ns kNone = std::numeric_limits<time::Ns>::min();
constexpr time::Ns kNoLate = std::numeric_limits<time::Ns>::max();
/// Inputs ahead of the IMU kept at most (about 27 s of 25 Hz fixes and 50 Hz odometry).
constexpr std::size_t kMaxWaiting = 2048;

}  // namespace

ReplayEkf::ReplayEkf(const EkfConfig& cfg)
    : cfg_(cfg),
      window_ns_(time::from_sec(cfg.max_fix_latency_s)),
      checkpoint_every_(std::max(1, cfg.checkpoint_every_imu)),
      head_ns_(kNone),
      prev_head_ns_(kNone),
      ekf_(cfg),
      late_from_(kNoLate) {
  checkpoints_.push_back({ekf_, -1, kNone, kNone});
}

const Ekf& ReplayEkf::filter() const {
  replay();
  return ekf_;
}

Counters ReplayEkf::counters() const {
  replay();
  Counters c = ekf_.counters();
  c.merge(refused_);
  return c;
}

std::size_t ReplayEkf::waiting() const {
  const auto it =
      std::partition_point(inputs_.begin(), inputs_.end(), [&](const Input& in) { return in.t <= head_ns_; });
  return static_cast<std::size_t>(inputs_.end() - it);
}

time::Ns ReplayEkf::oldest_replayable_ns() const { return checkpoints_.front().lo; }

void ReplayEkf::process_imu(const nav::ImuSample& imu) {
  replay();
  if (const auto why = invalid(imu)) {
    refused_.count(Stream::Imu, *why);
    return;
  }
  if (head_ns_ != kNone && imu.stamp_ns <= head_ns_) {
    refused_.count(Stream::Imu, Reason::OutOfOrder);
    return;
  }
  const int64_t index = imu_base_ + static_cast<int64_t>(imu_.size());
  imu_.push_back(imu);
  step_imu(imu, index, head_ns_);
  prev_head_ns_ = head_ns_;
  head_ns_ = imu.stamp_ns;
  trim();
}

void ReplayEkf::process_fix(const PositionFix& fix) {
  if (const auto why = invalid(fix, fix.planar || cfg_.two_d_mode)) {
    refused_.count(Stream::Fix, *why);
    return;
  }
  Input in{fix.stamp_ns, Kind::Fix, 0, fix, nav::OdomSample{}};
  add_input(std::move(in), Stream::Fix);
}

void ReplayEkf::process_odom(const nav::OdomSample& odom) {
  if (const auto why = invalid(odom)) {
    refused_.count(Stream::Odom, *why);
    return;
  }
  Input in{odom.stamp_ns, Kind::Odom, 0, PositionFix{}, odom};
  add_input(std::move(in), Stream::Odom);
}

void ReplayEkf::add_input(Input in, Stream stream) {
  const time::Ns t = in.t;
  if (t <= oldest_replayable_ns() || (head_ns_ != kNone && t < head_ns_ - window_ns_)) {
    refused_.count(stream, Reason::TooOld);
    return;
  }
  // Same stream, same stamp: a duplicate (the filter refuses those too).
  for (auto it = std::partition_point(inputs_.begin(), inputs_.end(), [&](const Input& q) { return q.t < t; });
       it != inputs_.end() && it->t == t; ++it) {
    if (it->kind == in.kind) {
      refused_.count(stream, Reason::OutOfOrder);
      return;
    }
  }
  if (t > head_ns_ && waiting() >= kMaxWaiting) {
    refused_.count(stream, Reason::NotInitialised);
    return;
  }
  in.seq = seq_++;
  const auto pos = std::upper_bound(inputs_.begin(), inputs_.end(), in, before);
  const auto it = inputs_.insert(pos, std::move(in));
  if (t > head_ns_) return;  // ahead of the IMU: applied when the prediction gets there
  // In the latest IMU interval and after everything applied in it: apply
  // now, as the filter alone would. Otherwise replay (lazily).
  const auto next = std::next(it);
  const bool last = next == inputs_.end() || next->t > head_ns_;
  if (late_from_ == kNoLate && t > prev_head_ns_ && last) {
    apply(ekf_, *it);
    return;
  }
  late_from_ = std::min(late_from_, t);
}

void ReplayEkf::step_imu(const nav::ImuSample& imu, int64_t index, time::Ns prev) const {
  ekf_.process_imu(imu);
  if ((index + 1) % checkpoint_every_ == 0) checkpoints_.push_back({ekf_, index, prev, imu.stamp_ns});
  apply_inputs(ekf_, prev, imu.stamp_ns);
}

void ReplayEkf::apply_inputs(Ekf& ekf, time::Ns lo, time::Ns hi) const {
  auto it = std::partition_point(inputs_.begin(), inputs_.end(), [&](const Input& in) { return in.t <= lo; });
  for (; it != inputs_.end() && it->t <= hi; ++it) apply(ekf, *it);
}

void ReplayEkf::apply(Ekf& ekf, const Input& in) {
  if (in.kind == Kind::Fix)
    ekf.process_fix(in.fix);
  else
    ekf.process_odom(in.odom);
}

std::size_t ReplayEkf::checkpoint_before(time::Ns t) const {
  std::size_t i = checkpoints_.size();
  while (i > 1 && !(checkpoints_[i - 1].lo < t)) --i;
  return i - 1;
}

std::optional<Ekf> ReplayEkf::filter_at(time::Ns t) const {
  replay();
  if (head_ns_ == kNone || t >= head_ns_) return ekf_;
  if (t <= oldest_replayable_ns()) return std::nullopt;
  const Checkpoint& c = checkpoints_[checkpoint_before(t)];
  Ekf e = c.ekf;
  apply_inputs(e, c.lo, c.hi);
  if (c.hi >= t) return e;
  time::Ns prev = c.hi;
  for (int64_t k = c.imu_index + 1; k < imu_base_ + static_cast<int64_t>(imu_.size()); ++k) {
    const nav::ImuSample& s = imu_[static_cast<std::size_t>(k - imu_base_)];
    e.process_imu(s);
    apply_inputs(e, prev, s.stamp_ns);
    if (s.stamp_ns >= t) break;
    prev = s.stamp_ns;
  }
  return e;
}

PoseWithCov ReplayEkf::state_at(time::Ns t) const {
  const std::optional<Ekf> e = filter_at(t);
  if (e) return e->state();
  PoseWithCov out;
  out.stamp_ns = t;
  out.valid = false;
  return out;
}

void ReplayEkf::replay() const {
  if (late_from_ == kNoLate) return;
  const time::Ns t = late_from_;
  late_from_ = kNoLate;
  // The latest checkpoint from before every input stamped >= t was applied
  // (one exists: add_input refused inputs at or before the oldest one's lo).
  checkpoints_.erase(checkpoints_.begin() + static_cast<std::ptrdiff_t>(checkpoint_before(t) + 1), checkpoints_.end());
  const Checkpoint& c = checkpoints_.back();
  const int64_t from = c.imu_index + 1;
  const time::Ns lo = c.lo, hi = c.hi;
  ekf_ = c.ekf;  // its counters too: the replay counts every input once again
  ++stats_.replays;
  apply_inputs(ekf_, lo, hi);
  time::Ns prev = hi;
  for (int64_t k = from; k < imu_base_ + static_cast<int64_t>(imu_.size()); ++k) {
    const nav::ImuSample& s = imu_[static_cast<std::size_t>(k - imu_base_)];
    step_imu(s, k, prev);
    prev = s.stamp_ns;
    ++stats_.replayed_imu;
  }
  // Measurements re-run: those stamped after lo that the IMU has reached.
  const auto a = std::partition_point(inputs_.begin(), inputs_.end(), [&](const Input& in) { return in.t <= lo; });
  const auto b =
      std::partition_point(inputs_.begin(), inputs_.end(), [&](const Input& in) { return in.t <= head_ns_; });
  stats_.replayed_measurements += static_cast<uint64_t>(b - a);
}

void ReplayEkf::trim() {
  if (head_ns_ == kNone) return;
  const time::Ns start = head_ns_ - window_ns_;
  // Keep the latest checkpoint that can replay any input from `start` on
  // (lo < start), and everything after it.
  std::size_t keep = 0;
  for (std::size_t i = 1; i < checkpoints_.size() && checkpoints_[i].lo < start; ++i) keep = i;
  checkpoints_.erase(checkpoints_.begin(), checkpoints_.begin() + static_cast<std::ptrdiff_t>(keep));
  const Checkpoint& c = checkpoints_.front();
  while (!imu_.empty() && imu_base_ <= c.imu_index) {
    imu_.pop_front();
    ++imu_base_;
  }
  while (!inputs_.empty() && inputs_.front().t <= c.lo) inputs_.pop_front();
}

void ReplayEkf::reset(time::Ns stamp_ns, const NavState& x, const Mat15& P, bool heading_known) {
  replay();
  ekf_.reset(stamp_ns, x, P, heading_known);
  const int64_t index = imu_base_ + static_cast<int64_t>(imu_.size()) - 1;
  const time::Ns lo = std::max(head_ns_, stamp_ns);
  checkpoints_.clear();
  checkpoints_.push_back({ekf_, index, lo, lo});
  imu_.clear();
  imu_base_ = index + 1;
  while (!inputs_.empty() && inputs_.front().t <= lo) inputs_.pop_front();
}

}  // namespace nr5g::nav
