// The three streams robot_sim produces, and the source interface that yields
// them in time order (simulation or replay of a recorded log).
//
// Frames (docs/robot_sim.md): W is the world frame (x east, y north, z up,
// origin at the start point), B the body frame (x forward, y left, z up,
// REP-103); the IMU sits at B. p_BinW is the position of B in W, q_BtoW the
// rotation taking B-vectors to W (the TUM quaternion).
#pragma once

#include <memory>
#include <optional>
#include <variant>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "nr5g/common/time.hpp"
#include "nr5g/nav/samples.hpp"

namespace nr5g::sim {

/// Exact state of the robot base at stamp_ns.
struct TruthSample {
  time::Ns stamp_ns = 0;
  Eigen::Vector3d p_BinW = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_BtoW = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_BinW = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_BinB = Eigen::Vector3d::Zero();  ///< body angular rate, in B
  Eigen::Vector3d a_BinW = Eigen::Vector3d::Zero();  ///< acceleration, in W
};

/// The IMU and odometry samples are the estimation kernel's types
/// (common/nav): robot_sim produces what the estimators consume.
using nav::ImuSample;
using nav::OdomSample;

using SensorEvent = std::variant<TruthSample, ImuSample, OdomSample>;

/// Stamp of any event.
time::Ns stamp_of(const SensorEvent& e);

/// A time-ordered stream of events. Events with equal stamps come in the
/// order truth, imu, odom (the variant index order).
class SensorSource {
 public:
  virtual ~SensorSource();
  /// The next event, or nullopt at the end of the run.
  virtual std::optional<SensorEvent> next() = 0;
};

using nav::gravity_W;

}  // namespace nr5g::sim
