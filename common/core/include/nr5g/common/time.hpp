// Scenario time and pacing.
//
// Every process works in scenario time taken from sample stamps (int64
// nanoseconds since the scenario start), never from the wall clock. Only the
// source of the world (robot_sim) paces: it holds each sample back until
// wall time catches up with scenario time divided by the rate factor.
#pragma once

#include <cstdint>

namespace nr5g::time {

using Ns = int64_t;
constexpr Ns kNsPerSec = 1'000'000'000;

constexpr double to_sec(Ns t) { return static_cast<double>(t) * 1e-9; }
/// Rounds to the nearest nanosecond.
Ns from_sec(double s);

/// Monotonic wall clock (for pacing and durations).
Ns steady_now_ns();
/// Real-time clock, the base of DDS source timestamps (for latencies).
Ns system_now_ns();

class Pacer {
 public:
  /// rate_factor: scenario seconds per wall second (1 = real time);
  /// 0 means "as fast as possible" (no waiting).
  /// `quantum`: wall-time granularity of the waits. Samples due within one
  /// quantum are released together at its end (at most `quantum` late), so
  /// downstream readers wake once per burst instead of once per sample;
  /// 0 releases every sample at its own due time.
  explicit Pacer(double rate_factor, Ns quantum = 0);
  /// Anchors scenario time `t0` at the current wall time.
  void start(Ns t0);
  /// Sleeps until the wall time that corresponds to scenario time `t`.
  void wait_until(Ns t);
  /// True when wait_until(t) would not sleep: `t` is released already, so a
  /// writer may keep collecting samples into the current burst.
  bool ready(Ns t) const;
  /// How far wall time is behind schedule at scenario time `t` (seconds, >= 0).
  double lag_s(Ns t) const;
  double rate_factor() const { return rate_; }

 private:
  Ns release_ns(Ns t) const;  ///< steady-clock time at which `t` is released
  double rate_;
  Ns quantum_ = 0;
  Ns wall0_ = 0;
  Ns t0_ = 0;
};

}  // namespace nr5g::time
