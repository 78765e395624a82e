// Holds a clock stream (IMU, odometry) until an upstream producer has handled
// everything up to the held samples' stamps, so an estimator sees its radio
// input and its IMU in stamp order whatever the scheduling: the lockstep
// experiment's determinism (docs/running.md, "Lockstep").
//
// The watermark is the upstream producer's progress (nr5g/progress, or the
// newest stamp of its own stream). A held sample is released when its stamp
// is <= the watermark, or when the newest held sample is `horizon` newer than
// it: a producer that has gone quiet (an outage: no PRS, no fixes) holds
// the estimator back by at most `horizon` of scenario time, never for good.
// horizon <= 0 disables holding (real-time use: every sample at once).
// Pure logic, no DDS, no threads.
#pragma once

#include <algorithm>
#include <cstdint>
#include <deque>
#include <utility>

#include "nr5g/common/time.hpp"

namespace nr5g::time {

template <class T>
class HoldQueue {
 public:
  explicit HoldQueue(Ns horizon) : horizon_(horizon) {}

  bool enabled() const { return horizon_ > 0; }
  /// Queues a sample (stamps in arrival order; they need not increase).
  void push(Ns stamp, T item) {
    newest_ = std::max(newest_, stamp);
    q_.emplace_back(stamp, std::move(item));
  }
  /// The upstream producer has handled its input up to `t` (never goes back).
  void set_watermark(Ns t) {
    if (t > watermark_) watermark_ = t;
  }
  Ns watermark() const { return watermark_; }
  /// Calls f(item) for every releasable sample, in arrival order.
  template <class F>
  void release(F&& f) {
    while (!q_.empty()) {
      const Ns s = q_.front().first;
      const bool by_watermark = s <= watermark_;
      const bool by_horizon = newest_ - s >= horizon_;
      if (enabled() && !by_watermark && !by_horizon) break;
      if (enabled() && !by_watermark) ++by_horizon_;
      auto item = std::move(q_.front().second);
      q_.pop_front();
      f(item);
    }
  }
  /// Releases everything (end of input).
  template <class F>
  void drain(F&& f) {
    while (!q_.empty()) {
      auto item = std::move(q_.front().second);
      q_.pop_front();
      f(item);
    }
  }
  std::size_t size() const { return q_.size(); }
  /// Samples released because the producer was quiet for `horizon`, not by its watermark.
  uint64_t released_by_horizon() const { return by_horizon_; }

 private:
  static constexpr Ns kNone = INT64_MIN;
  Ns horizon_;
  Ns watermark_ = kNone;
  Ns newest_ = kNone;
  uint64_t by_horizon_ = 0;
  std::deque<std::pair<Ns, T>> q_;
};

}  // namespace nr5g::time
