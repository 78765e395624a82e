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

/// IMU measurement (noisy unless imu.noise is false).
struct ImuSample {
  time::Ns stamp_ns = 0;
  Eigen::Vector3d f_B = Eigen::Vector3d::Zero();  ///< specific force R_BtoW^T (a_BinW - g_W)
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();  ///< angular rate of B, in B
};

/// Wheel odometry: body twist, with the 1-sigma a consumer should assume.
struct OdomSample {
  time::Ns stamp_ns = 0;
  Eigen::Vector3d v_B = Eigen::Vector3d::Zero();  ///< velocity of B in B (x forward)
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();  ///< angular rate of B in B
  double v_sigma_mps = 0.0;
  double w_sigma_radps = 0.0;
};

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

/// Gravity in W (standard gravity, z up).
inline Eigen::Vector3d gravity_W() { return Eigen::Vector3d(0.0, 0.0, -9.80665); }

}  // namespace nr5g::sim
