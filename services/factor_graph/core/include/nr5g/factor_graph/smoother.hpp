// factor_graph: the paper's Front-End Block (sec. 3.3) as a Ceres fixed-lag
// smoother. Keyframes at the 5G epochs hold R (SO(3) manifold), p, v and the
// IMU biases (and a clock bias in TDoA mode); IMU preintegration factors link
// them; range factors (tight, `default`) or position factors (loose, the
// paper's NR5G factor), wheel-odometry and RSSI pose factors attach to them;
// keyframes leaving the window are marginalised into a prior. The newest
// keyframe, propagated with every IMU sample, is the 200 Hz output.
// Deterministic, single-threaded, no DDS. Design: docs/estimation.md.
//
// FixedLagSmoother is a thin facade over the pieces below (the split of
// OpenVINS: initialiser, propagator, updater). It routes each input through
// them in the order that makes the result, and holds only the radio epochs
// waiting for the IMU, the initialised flag and the update stats:
//   InputGate (input_gate.hpp)                    validation, stamp order, counters
//   ImuBuffer (imu_buffer.hpp)                    the IMU samples still needed
//   StartupInitialiser (startup_initialiser.hpp)  start-up EKF -> first keyframe and prior
//   KeyframeWindow (keyframe_window.hpp)          keyframes, factors, marginalisation, solve
//   OutputPropagator (output_propagator.hpp)      the 200 Hz output, coasting
//   KeyframeHistory (keyframe_history.hpp)        marginalised states, TUM
#pragma once

#include <cstddef>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "nr5g/common/time.hpp"
#include "nr5g/factor_graph/imu_buffer.hpp"
#include "nr5g/factor_graph/input_gate.hpp"
#include "nr5g/factor_graph/keyframe_history.hpp"
#include "nr5g/factor_graph/output_propagator.hpp"
#include "nr5g/factor_graph/smoother_config.hpp"
#include "nr5g/factor_graph/startup_initialiser.hpp"
#include "nr5g/factor_graph/update_stats.hpp"
#include "nr5g/nav/samples.hpp"

namespace nr5g::factor_graph {

/// Holds the ceres::Problem: behind a pointer so that Ceres stays out of
/// this header (and of every node, shell and RunConfig user).
class KeyframeWindow;

class FixedLagSmoother {
 public:
  explicit FixedLagSmoother(const SmootherConfig& cfg);
  ~FixedLagSmoother();
  FixedLagSmoother(const FixedLagSmoother&) = delete;
  FixedLagSmoother& operator=(const FixedLagSmoother&) = delete;

  void add_imu(const nav::ImuSample& imu);
  void add_odom(const nav::OdomSample& odom);
  /// Tight coupling input (ignored in loose mode).
  void add_range_epoch(const RangeEpoch& epoch);
  /// Loose coupling input, the paper's NR5G factor (ignored in tight mode).
  void add_position_fix(const PositionFix& fix);
  /// RSSI pose of the BEB (base point, 2D or 3D).
  void add_rssi_pose(const PositionFix& pose);

  /// The newest keyframe propagated to the last IMU stamp, with covariance.
  PoseWithCov latest() const;
  bool initialised() const { return initialised_; }
  /// Every keyframe's pose: marginalised (final) ones, then the window's current estimates.
  std::vector<SmoothedPose> history() const;
  /// Writes history() as TUM lines "t x y z qx qy qz qw" (t in seconds).
  bool write_tum(const std::string& path) const;
  const Counters& counters() const { return gate_.counters(); }
  const UpdateStats& last_update() const { return stats_; }
  const SmootherConfig& config() const { return cfg_; }
  std::size_t window_size() const;

 private:
  void process_pending();
  void process_radio(const RadioEpoch& r);
  void start(const FirstKeyframe& first, const RadioEpoch& r);
  void add_keyframe(time::Ns t, const RadioEpoch* r);
  void solve_and_publish(time::Ns t);

  // Declared in construction order: the pieces keep references to cfg_ and
  // to the gate's counters.
  SmootherConfig cfg_;
  InputGate gate_;
  ImuBuffer imu_;
  StartupInitialiser init_;
  std::unique_ptr<KeyframeWindow> window_;  ///< never null
  OutputPropagator output_;
  KeyframeHistory history_;
  std::deque<RadioEpoch> pending_;  ///< radio epochs waiting for the IMU to reach their stamp
  bool initialised_ = false;
  UpdateStats stats_;
};

}  // namespace nr5g::factor_graph
