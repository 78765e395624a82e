// The robot's ground-truth motion over the field (paper sec. 4, Fig. 5):
// a loop around the right half (solar panels: large-radius corners and a
// weave along the panel rows), back through the barn, a loop around the left
// half (open, fences: long straights, tight corners), ending near the start.
// The path lies on the terrain; the body z axis is the terrain normal and the
// body x axis the 3D direction of travel (no body lateral/vertical velocity).
#pragma once

#include "nr5g/common/time.hpp"
#include "nr5g/robot_sim/config.hpp"
#include "nr5g/robot_sim/planar_path.hpp"
#include "nr5g/robot_sim/samples.hpp"
#include "nr5g/robot_sim/speed_profile.hpp"
#include "nr5g/robot_sim/terrain.hpp"

namespace nr5g::sim {

/// The corner polyline of the default loop, derived from the field and barn
/// geometry (docs/robot_sim.md lists the numbers for the paper's field).
PlanarPath make_field_path(const WorldConfig& world, const TrajectoryConfig& traj);

class Trajectory {
 public:
  /// Throws config::ConfigError when the path does not fit the field (edge margin).
  explicit Trajectory(const RobotSimConfig& cfg);

  /// Exact state at scenario time t (clamped to [0, duration]).
  TruthSample at(time::Ns t) const;
  time::Ns duration_ns() const { return duration_ns_; }
  /// Planar arc length of the path.
  double length_m() const { return path_.length_m(); }
  /// First time x < world.barn_x_min_m: the robot leaves the barn into the open
  /// left half (the paper's LIO-SAM failure split between prior and post).
  time::Ns split_ns() const { return split_ns_; }

  const PlanarPath& path() const { return path_; }
  const Terrain& terrain() const { return terrain_; }
  const SpeedProfile& speed_profile() const { return speed_; }

 private:
  PlanarPath path_;
  Terrain terrain_;
  SpeedProfile speed_;
  time::Ns duration_ns_ = 0;
  time::Ns split_ns_ = 0;
};

}  // namespace nr5g::sim
