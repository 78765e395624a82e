// The smoothed trajectory: every keyframe's final pose once it has been
// marginalised out of the window, and the TUM file of it with the window's
// current estimates appended. Only the pose is kept (64 bytes a keyframe,
// 5.8 MB an hour at 25 Hz; a whole KeyframeState with its covariance was 2 kB,
// 180 MB an hour: the soak benchmark's factor_graph grew by 104 MiB/h).
// Design: docs/estimation.md ("History").
#pragma once

#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "nr5g/common/time.hpp"
#include "nr5g/nav/nav_state.hpp"

namespace nr5g::factor_graph {

/// An optimised keyframe state (the smoothed trajectory once it left the window).
struct KeyframeState {
  time::Ns stamp_ns = 0;
  nav::NavState x;
  double clock_bias_m = 0.0;
  bool coasting = false;
  nav::Mat15 cov = nav::Mat15::Identity();  ///< when it was the newest
};

/// A smoothed pose: what the trajectory file holds of a keyframe.
struct SmoothedPose {
  time::Ns stamp_ns = 0;
  Eigen::Vector3d p_BinW = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_BtoW = Eigen::Quaterniond::Identity();
};

class KeyframeHistory {
 public:
  /// A keyframe leaving the window: its pose is final.
  void add(const KeyframeState& s);
  /// The marginalised poses, then `window`'s (the window's current estimates, oldest first).
  std::vector<SmoothedPose> with(const std::vector<KeyframeState>& window) const;
  /// Writes with(window) as TUM lines "t x y z qx qy qz qw" (t in seconds).
  bool write_tum(const std::string& path, const std::vector<KeyframeState>& window) const;

 private:
  std::vector<SmoothedPose> poses_;
};

}  // namespace nr5g::factor_graph
