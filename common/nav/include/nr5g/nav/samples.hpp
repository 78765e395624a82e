// The inertial and odometry samples every estimator consumes, whoever
// produced them (robot_sim, a replay, a real robot's drivers).
//
// Frames (docs/conventions.md): W is the world frame (x east, y north, z up),
// B the body frame (x forward, y left, z up, REP-103); the IMU sits at B.
#pragma once

#include <Eigen/Core>

#include "nr5g/common/time.hpp"

namespace nr5g::nav {

/// IMU measurement.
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

/// Gravity in W (standard gravity, z up).
inline Eigen::Vector3d gravity_W() { return Eigen::Vector3d(0.0, 0.0, -9.80665); }

}  // namespace nr5g::nav
