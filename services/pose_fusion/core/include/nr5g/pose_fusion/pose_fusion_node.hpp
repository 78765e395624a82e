// The pose_fusion node: the UEB's EKF (ReplayEkf: late fixes and odometry
// applied at their own stamp) with its output policy, for the DDS shell and
// the batch runner alike: one pose per IMU sample once the filter is
// initialised, none while it is diverged (counted as withheld), and every
// change of the filter's health reported with its reason. An IMU sample the
// filter cannot take (not finite, not newer than the last one) is refused
// here and gives no pose: a pose is always a new stamp.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "nr5g/nav/replay_ekf.hpp"

namespace nr5g::pose_fusion {

class PoseFusionNode {
 public:
  struct Sink {
    std::function<void(const nav::PoseWithCov&)> pose;  ///< nr5g/ue_pose
    /// The health went from `from` to `to` at filter time `t_ns`, for `why`.
    std::function<void(nav::EkfHealth from, nav::EkfHealth to, const std::string& why, time::Ns t_ns)> health;
  };

  PoseFusionNode(const nav::EkfConfig& cfg, Sink sink) : ekf_(cfg), sink_(std::move(sink)) {}

  /// Predicts and hands out the pose; false (nothing handed out, counted
  /// in counters()) when the sample is refused.
  bool imu(const nav::ImuSample& s);
  void odom(const nav::OdomSample& s) { ekf_.process_odom(s); }
  void fix(const nav::PositionFix& f) { ekf_.process_fix(f); }

  const nav::ReplayEkf& ekf() const { return ekf_; }
  /// The filter's counters plus the IMU samples this node refused.
  nav::Counters counters() const;
  uint64_t published() const { return published_; }
  uint64_t withheld() const { return withheld_; }

 private:
  nav::ReplayEkf ekf_;
  Sink sink_;
  nav::EkfHealth health_ = nav::EkfHealth::Initialising;
  uint64_t published_ = 0, withheld_ = 0;
  time::Ns last_imu_ns_ = INT64_MIN;
  nav::Counters refused_;
};

}  // namespace nr5g::pose_fusion
