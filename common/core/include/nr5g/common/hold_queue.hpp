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
//
// The horizon is scenario time, so it only ends a hold while newer input
// comes. When the consumer's own progress paces its input (robot_sim's gate
// waits for it), a producer that is gone (killed, stopped) would stop both:
// the stall rule (set_stall, heard, tick) then opens the queue after
// `stall` of wall time in which the producer was not heard (every process
// repeats its progress every 0.5 s, moving or not) while samples are held,
// until it is heard again, as robot_sim's gate does. A producer that is
// heard but slow (busy, starved of CPU) is waited for: it is not gone.
// Pure logic, no DDS, no threads: the caller passes the wall time.
#pragma once

#include <algorithm>
#include <cstdint>
#include <deque>
#include <iterator>
#include <utility>

#include "nr5g/common/time.hpp"

namespace nr5g::time {

template <class T>
class HoldQueue {
 public:
  explicit HoldQueue(Ns horizon) : horizon_(horizon) {}

  bool enabled() const { return horizon_ > 0; }
  /// Queues a sample in stamp order, then `rank` order (two streams with
  /// the same stamps, e.g. IMU 0 and odometry 1, come out in one order
  /// whatever order their batches arrived in), after equal keys.
  void push(Ns stamp, T item, int rank = 0) {
    newest_ = std::max(newest_, stamp);
    auto it = q_.end();
    while (it != q_.begin()) {
      const auto& p = *std::prev(it);
      if (p.stamp < stamp || (p.stamp == stamp && p.rank <= rank)) break;
      --it;
    }
    q_.insert(it, Held{stamp, rank, std::move(item)});
  }
  /// The upstream producer has handled its input up to `t` (never goes back).
  void set_watermark(Ns t) {
    watermark_ = std::max(watermark_, t);
    if (rejoining_ && t >= last_released_) {  // the restarted producer has caught up: held again
      rejoining_ = false;
      open_ = false;
    }
  }
  /// The producer restarted: it missed the input in between, and its
  /// progress starts again from nothing, so a consumer that waited for it
  /// could wait for ever (rem_mapper and factor_graph wait for each other).
  /// Open until a watermark reaches what has been released already.
  void rejoin() {
    rejoining_ = true;
    open_ = true;
  }
  /// Wall time without hearing the producer, while samples are held, after
  /// which the queue opens (0: never).
  void set_stall(Ns stall) { stall_ = stall; }
  Ns stall() const { return stall_; }
  Ns horizon() const { return horizon_; }
  /// The producer (every one, for several) was heard at wall time `wall`:
  /// it is alive; a queue open for a stall holds again.
  void heard(Ns wall) {
    if (wall > last_heard_wall_) {
      last_heard_wall_ = wall;
      if (!rejoining_) open_ = false;
    }
  }
  /// The wall clock, now and then (every few hundred ms); true when the
  /// queue has just opened for a stall.
  bool tick(Ns wall_now) {
    if (stall_ <= 0 || !enabled() || q_.empty()) return false;
    if (last_heard_wall_ == kNone) last_heard_wall_ = wall_now;  // never heard yet: the clock starts
    if (open_ || wall_now - last_heard_wall_ <= stall_) return false;
    open_ = true;
    ++stalls_;
    return true;
  }
  /// Open for a stall: everything goes at once until the producer is heard.
  bool open() const { return open_; }
  uint64_t stalls() const { return stalls_; }
  Ns watermark() const { return watermark_; }
  /// Calls f(item) for every releasable sample, in stamp order.
  template <class F>
  void release(F&& f) {
    while (!q_.empty()) {
      const Ns s = q_.front().stamp;
      const bool by_watermark = s <= watermark_;
      const bool by_horizon = newest_ - s >= horizon_;
      if (enabled() && !by_watermark && !by_horizon && !open_) break;
      if (enabled() && !by_watermark) ++(by_horizon ? by_horizon_ : by_stall_);
      auto item = std::move(q_.front().item);
      last_released_ = std::max(last_released_, q_.front().stamp);
      q_.pop_front();
      f(item);
    }
  }
  /// Releases everything (end of input).
  template <class F>
  void drain(F&& f) {
    while (!q_.empty()) {
      auto item = std::move(q_.front().item);
      last_released_ = std::max(last_released_, q_.front().stamp);
      q_.pop_front();
      f(item);
    }
  }
  std::size_t size() const { return q_.size(); }
  /// The oldest held stamp (INT64_MIN when nothing is held), for logs.
  Ns oldest_held() const { return q_.empty() ? kNone : q_.front().stamp; }
  /// The newest stamp pushed so far (INT64_MIN before).
  Ns newest() const { return newest_; }
  /// Everything with a stamp <= this has been released: just before the
  /// oldest held sample, or when nothing is held the newest stamp pushed
  /// (or `upstream`, the producer's own progress, if later: it has handed
  /// over everything up to there). Stamps must be pushed in order. The
  /// consumer's progress, to report once the released samples' outputs are
  /// written. INT64_MIN before anything is known.
  Ns released_through(Ns upstream = kNone) const {
    return q_.empty() ? std::max(newest_, upstream) : q_.front().stamp - 1;
  }
  /// The newest stamp released so far (INT64_MIN before): unlike
  /// released_through, a stamp whose sample has really gone out, so its
  /// outputs exist.
  Ns last_released() const { return last_released_; }
  /// Samples released because the producer was quiet for `horizon`, not by its watermark.
  uint64_t released_by_horizon() const { return by_horizon_; }
  /// Samples released while open for a stall.
  uint64_t released_by_stall() const { return by_stall_; }

 private:
  static constexpr Ns kNone = INT64_MIN;
  Ns horizon_;
  Ns watermark_ = kNone;
  Ns newest_ = kNone;
  Ns last_released_ = kNone;
  uint64_t by_horizon_ = 0;
  uint64_t by_stall_ = 0;
  Ns stall_ = 0;
  Ns last_heard_wall_ = kNone;
  bool open_ = false;
  bool rejoining_ = false;
  uint64_t stalls_ = 0;
  struct Held {
    Ns stamp;
    int rank;
    T item;
  };
  std::deque<Held> q_;
};

}  // namespace nr5g::time
