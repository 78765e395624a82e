// The smoother's 200 Hz output (OpenVINS's propagator role): the newest
// keyframe's state and marginal covariance, restarted after every solve and
// propagated with every IMU sample (nav::propagate, the EKF's predict), and
// the radio bookkeeping behind coasting: the output is flagged coasting, and
// keyframes come on IMU and odometry alone, when the radio stops.
// Design: docs/estimation.md ("Fixed-lag smoother", "Output", "Outage").
#pragma once

#include "nr5g/common/time.hpp"
#include "nr5g/factor_graph/imu_buffer.hpp"
#include "nr5g/factor_graph/smoother_config.hpp"
#include "nr5g/nav/nav_state.hpp"
#include "nr5g/nav/samples.hpp"

namespace nr5g::factor_graph {

class OutputPropagator {
 public:
  /// `cfg` must outlive it (the smoother owns both).
  explicit OutputPropagator(const SmootherConfig& cfg) : cfg_(cfg) {}

  /// Propagates the output to a new IMU sample (if newer than the output).
  void propagate(const nav::ImuSample& imu);
  /// Restarts from the newest keyframe (x, P at t), then propagates with the
  /// buffered samples after t.
  void reset(time::Ns t, const nav::NavState& x, const nav::Mat15& P, const ImuBuffer& imu);
  /// A radio epoch is used: its stamp, and the IMU time it arrived at.
  void note_radio(time::Ns stamp_ns, time::Ns arrival_ns) {
    last_radio_ns_ = stamp_ns;
    last_radio_arrival_ns_ = arrival_ns;
  }
  /// No radio epoch has arrived for coast_after_s of IMU time at t: time
  /// for keyframes on IMU and odometry alone. Counted from the arrival, not
  /// the stamp: radio that comes late but comes (a busy machine, a 5G link)
  /// must find its keyframe slot free, not taken by a coast keyframe stamped
  /// after it.
  bool radio_silent(time::Ns t) const { return time::to_sec(t - last_radio_arrival_ns_) > cfg_.coast_after_s; }

  /// The output at the last IMU stamp, with covariance; coasting when the
  /// newest radio stamp is over coast_after_s older.
  PoseWithCov pose() const;
  /// The output covariance now (the RSSI gate's prediction, the fallback of a non-finite marginal).
  const nav::Mat15& covariance() const { return P_; }

 private:
  const SmootherConfig& cfg_;
  nav::NavState x_;
  nav::Mat15 P_ = nav::Mat15::Identity();
  time::Ns stamp_ns_ = 0;
  nav::ImuSample imu_;  ///< the sample at stamp_ns_ (the next step's start)
  time::Ns last_radio_ns_ = -1;
  time::Ns last_radio_arrival_ns_ = -1;  ///< IMU time at which the last radio epoch was used
};

}  // namespace nr5g::factor_graph
