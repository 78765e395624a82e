// ReplayEkf: the Ekf for inputs that arrive late, in bursts or out of order
// (a busy machine; issue 13). Every fix and odometry sample is applied at its
// own stamp, exactly: the filter keeps a checkpoint (a copy of the whole Ekf)
// every checkpoint_every_imu IMU samples and a log of the inputs since the
// oldest checkpoint that is still needed; an input older than the latest IMU
// sample restores the latest checkpoint before its stamp and re-runs the
// logged inputs with it inserted in stamp order. Inputs ahead of the IMU wait
// for it. Older than max_fix_latency_s (the window) vs the latest IMU sample:
// TooOld. The result depends only on the set of inputs, not on the order or
// the lateness in which they arrived (within the window).
// Design: docs/estimation.md ("Late inputs: rewind and replay").
#pragma once

#include <optional>

#include <cstdint>
#include <deque>
#include <string>

#include "nr5g/common/time.hpp"
#include "nr5g/nav/counters.hpp"
#include "nr5g/nav/ekf.hpp"
#include "nr5g/nav/measurements.hpp"
#include "nr5g/nav/samples.hpp"

namespace nr5g::nav {

/// What the rewinds cost (for the logs and the tests).
struct ReplayStats {
  uint64_t replays = 0;                ///< rewinds (one per late batch of inputs)
  uint64_t replayed_imu = 0;           ///< IMU samples re-run
  uint64_t replayed_measurements = 0;  ///< fixes and odometry samples re-run (the late ones included)
};

class ReplayEkf {
 public:
  explicit ReplayEkf(const EkfConfig& cfg);

  void process_imu(const nav::ImuSample& imu);
  void process_fix(const PositionFix& fix);
  void process_odom(const nav::OdomSample& odom);

  // The filter at the latest IMU sample with every input received so far
  // whose stamp it has reached. Late inputs are replayed lazily: at the next
  // IMU sample or at the first of these calls (hence the mutable members),
  // so a burst of late inputs costs one replay.
  PoseWithCov state() const { return filter().state(); }
  /// The state at the first IMU sample at or after t (within one IMU period
  /// of t), with every input received so far of stamp up to that sample:
  /// re-run on a copy from the checkpoint before t. t at or after the latest
  /// IMU sample: state(). Not valid if t is older than the replay window.
  PoseWithCov state_at(time::Ns t) const;
  /// The whole filter at that sample (as state_at); none if t is older than the window.
  std::optional<Ekf> filter_at(time::Ns t) const;
  EkfHealth health() const { return filter().health(); }
  std::string health_reason() const { return filter().health_reason(); }
  const NavState& nav() const { return filter().nav(); }
  const Mat15& covariance() const { return filter().covariance(); }
  time::Ns stamp_ns() const { return filter().stamp_ns(); }
  bool initialised() const { return filter().initialised(); }
  bool heading_initialised() const { return filter().heading_initialised(); }
  /// The filter's counters (re-counted on every replay, so each input is
  /// counted once) plus the inputs refused on arrival (invalid, TooOld,
  /// duplicate stamps, too many waiting for the IMU). Inputs still waiting
  /// for the IMU are not counted yet.
  Counters counters() const;
  const EkfConfig& config() const { return cfg_; }
  const Ekf& filter() const;
  const ReplayStats& replay_stats() const { return stats_; }
  /// Inputs ahead of the latest IMU sample, waiting for it.
  std::size_t waiting() const;

  /// Sets the full state (Ekf::reset); inputs before stamp_ns are TooOld afterwards.
  void reset(time::Ns stamp_ns, const NavState& x, const Mat15& P, bool heading_known);

 private:
  enum class Kind : uint8_t { Fix = 0, Odom = 1 };  ///< order at equal stamps
  struct Input {
    time::Ns t;
    Kind kind;
    uint64_t seq;  ///< arrival order: the last tie-break
    PositionFix fix;
    nav::OdomSample odom;
  };
  static bool before(const Input& a, const Input& b) {
    if (a.t != b.t) return a.t < b.t;
    if (a.kind != b.kind) return a.kind < b.kind;
    return a.seq < b.seq;
  }
  /// The filter after IMU sample imu_index (absolute; -1: none) with every
  /// input stamped <= lo applied; replay continues with the inputs in (lo, hi].
  struct Checkpoint {
    Ekf ekf;
    int64_t imu_index;
    time::Ns lo, hi;
  };

  void add_input(Input in, Stream stream);
  void step_imu(const nav::ImuSample& imu, int64_t index, time::Ns prev) const;
  void apply_inputs(Ekf& ekf, time::Ns lo, time::Ns hi) const;
  static void apply(Ekf& ekf, const Input& in);
  std::size_t checkpoint_before(time::Ns t) const;  ///< latest with lo < t
  void replay() const;                              ///< if a late input is pending
  void trim();
  time::Ns oldest_replayable_ns() const;

  EkfConfig cfg_;
  time::Ns window_ns_;
  int64_t checkpoint_every_;
  std::deque<nav::ImuSample> imu_;  ///< after the oldest checkpoint's sample
  int64_t imu_base_ = 0;            ///< absolute index of imu_.front()
  time::Ns head_ns_;                ///< latest IMU stamp (INT64_MIN: none yet)
  time::Ns prev_head_ns_;           ///< the one before
  std::deque<Input> inputs_;        ///< sorted (before()), stamps > the oldest checkpoint's lo
  uint64_t seq_ = 0;
  Counters refused_;  ///< counted on arrival, never replayed
  mutable Ekf ekf_;   ///< the filter at head_ns_
  mutable std::deque<Checkpoint> checkpoints_;
  mutable time::Ns late_from_;  ///< earliest late input not yet applied (INT64_MAX: none)
  mutable ReplayStats stats_;
};

}  // namespace nr5g::nav
