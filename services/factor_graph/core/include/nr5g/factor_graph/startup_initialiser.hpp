// The smoother's start-up (OpenVINS's initialiser role): before the first
// keyframe the kernel's ReplayEkf, fed with the IMU, the odometry and the
// radio (a fix, or in tight coupling the kernel's multilateration of the
// epoch's ranges), levels the IMU, initialises the heading from the motion
// and runs init_settle_s with it; its state and covariance at the epoch's
// stamp become the first keyframe and its prior. Design: docs/estimation.md
// ("Fixed-lag smoother", "Start-up").
#pragma once

#include <optional>

#include "nr5g/common/time.hpp"
#include "nr5g/factor_graph/input_gate.hpp"
#include "nr5g/factor_graph/smoother_config.hpp"
#include "nr5g/nav/nav_state.hpp"
#include "nr5g/nav/replay_ekf.hpp"
#include "nr5g/nav/samples.hpp"

namespace nr5g::factor_graph {

/// The first keyframe: the start-up filter's state at the epoch's stamp,
/// and the covariance of its prior.
struct FirstKeyframe {
  time::Ns stamp_ns = 0;
  nav::NavState x;
  nav::Mat15 cov = nav::Mat15::Identity();
};

class StartupInitialiser {
 public:
  /// `cfg` and `counters` must outlive it (the smoother owns them).
  StartupInitialiser(const SmootherConfig& cfg, Counters& counters);

  void add_imu(const nav::ImuSample& imu) { ekf_.process_imu(imu); }
  void add_odom(const nav::OdomSample& odom) { ekf_.process_odom(odom); }
  /// A radio epoch the IMU has reached, counted NotInitialised (TooFewRanges
  /// if it gives no fix); the first keyframe once the heading has been known
  /// for init_settle_s of radio time.
  std::optional<FirstKeyframe> add_radio(const RadioEpoch& r);
  /// The start-up filter's pose (the smoother's output before the first keyframe).
  PoseWithCov state() const { return ekf_.state(); }

 private:
  std::optional<PositionFix> multilaterate(const RangeEpoch& e) const;
  FirstKeyframe first_keyframe(time::Ns t) const;

  const SmootherConfig& cfg_;
  Counters& counters_;
  nav::ReplayEkf ekf_;  ///< the start-up filter: late fixes at their stamp
  time::Ns heading_since_ns_ = -1;
  std::optional<PositionFix> last_mlat_;
};

}  // namespace nr5g::factor_graph
