// The smoother's window and marginaliser (OpenVINS's updater role): the
// keyframes in the ceres::Problem with their factors (IMU preintegration
// between consecutive keyframes; range or position, odometry and RSSI pose
// factors on one; the prior on the oldest), the marginalisation of the
// oldest keyframe into that prior, the solve, and the newest keyframe's
// marginal covariance. Design: docs/estimation.md ("Factors", "Fixed-lag
// smoother", "Marginalisation").
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <vector>

#include <ceres/problem.h>

#include "nr5g/common/time.hpp"
#include "nr5g/factor_graph/imu_buffer.hpp"
#include "nr5g/factor_graph/input_gate.hpp"
#include "nr5g/factor_graph/keyframe_history.hpp"
#include "nr5g/factor_graph/smoother_config.hpp"
#include "nr5g/factor_graph/so3_manifold.hpp"
#include "nr5g/factor_graph/startup_initialiser.hpp"
#include "nr5g/factor_graph/update_stats.hpp"
#include "nr5g/nav/nav_state.hpp"
#include "nr5g/nav/samples.hpp"

namespace nr5g::factor_graph {

class Preintegration;

class KeyframeWindow {
 public:
  /// `cfg` and `counters` must outlive it (the smoother owns them).
  KeyframeWindow(const SmootherConfig& cfg, Counters& counters);
  ~KeyframeWindow();
  KeyframeWindow(const KeyframeWindow&) = delete;
  KeyframeWindow& operator=(const KeyframeWindow&) = delete;

  /// The newest odometry sample (attached to the next keyframe near it).
  void add_odom(const nav::OdomSample& odom) { last_odom_ = odom; }
  /// An RSSI pose waiting for its keyframe.
  void add_rssi_pose(const PositionFix& pose) { rssi_.push_back(pose); }

  /// The first keyframe with its prior, the epoch's radio factors and the
  /// RSSI poses near it. `P_out`: the output covariance (the RSSI gate).
  void start(const FirstKeyframe& first, const RadioEpoch& r, const nav::Mat15& P_out);
  /// A keyframe at t predicted from the newest one by the preintegration
  /// from `imu`, with its IMU, odometry, radio (`r`; none while coasting)
  /// and RSSI factors. False, counted OutOfOrder, if t is not after the
  /// newest keyframe.
  bool add_keyframe(time::Ns t, const RadioEpoch* r, const ImuBuffer& imu, const nav::Mat15& P_out);
  /// Marginalises the oldest keyframe into a prior on the next one; returns its final state.
  KeyframeState marginalize_oldest();
  /// Solves the window, then the newest keyframe's marginal covariance
  /// (`P_fallback` if that is not finite).
  void solve(const nav::Mat15& P_fallback, UpdateStats& stats);

  std::size_t size() const { return window_.size(); }
  bool empty() const { return window_.empty(); }
  time::Ns newest_stamp() const;
  /// The newest keyframe's state and covariance (the output restarts from it).
  KeyframeState newest() const;
  /// The current estimates, oldest first.
  std::vector<KeyframeState> states() const;

 private:
  struct Keyframe;
  std::shared_ptr<Preintegration> preintegrate(const Keyframe& ki, time::Ns t, const ImuBuffer& imu) const;
  void add_blocks(Keyframe& k);
  void attach_odom(Keyframe& kj, time::Ns t);
  void attach_radio(Keyframe& kf, const RadioEpoch& r);
  void attach_rssi(Keyframe& kf, const RadioEpoch* r, const nav::Mat15& P_out);
  void add_factor(Keyframe& owner, ceres::CostFunction* cost, ceres::LossFunction* loss, std::vector<double*> blocks);
  nav::Mat15 newest_covariance();
  ceres::LossFunction* make_loss() const;

  const SmootherConfig& cfg_;
  Counters& counters_;
  So3Manifold so3_;
  std::unique_ptr<ceres::Problem> problem_;
  std::deque<std::unique_ptr<Keyframe>> window_;
  std::deque<PositionFix> rssi_;
  std::optional<nav::OdomSample> last_odom_;
  time::Ns last_odom_factor_ns_ = -1;
  double rssi_gate_[4] = {};
};

}  // namespace nr5g::factor_graph
