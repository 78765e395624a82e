// Plain input and output structs of the estimators (no DDS types). The DDS
// shells and the batch runner convert their messages into these.
//
// Frames (docs/robot_sim.md, docs/estimation.md): W world (x east, y north,
// z up), B body (x forward, y left, z up; the IMU sits at B), A the UE antenna
// (p_AinB lever arm), G a gNB antenna.
#pragma once

#include <limits>

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "nr5g/common/time.hpp"

namespace nr5g::nav {

/// One range (a pseudorange in TDoA mode) to a gNB antenna at p_GinW.
struct RangeMeasurement {
  uint32_t gnb_id = 0;
  Eigen::Vector3d p_GinW = Eigen::Vector3d::Zero();
  double range_m = 0.0;
  double sigma_m = 1.0;
  /// The receiver's NLoS score in [0, 1] (nr5g/ue_measurements); NaN: none.
  double nlos_score = std::numeric_limits<double>::quiet_NaN();
};

/// All ranges of one PRS epoch. tdoa: ranges share one unknown clock bias
/// (metres), estimated per epoch.
struct RangeEpoch {
  time::Ns stamp_ns = 0;
  std::vector<RangeMeasurement> ranges;
  bool tdoa = false;
};

/// Which point of the robot an absolute position refers to.
enum class FixPoint : uint8_t {
  Antenna,  ///< the UE antenna A (ue_receiver fixes): p = p_BinW + R_BtoW p_AinB
  Base,     ///< the base B (the EKF's ue_pose, the RSSI pose)
};

/// An absolute position with its covariance (W, m^2).
struct PositionFix {
  time::Ns stamp_ns = 0;
  Eigen::Vector3d p_inW = Eigen::Vector3d::Zero();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Identity();
  FixPoint point = FixPoint::Antenna;
  bool planar = false;  ///< true: only x, y are measured (the RSSI pose in 2D)
};

/// Estimator output: pose of B in W with the 6x6 covariance of
/// [dp (W, m), dtheta (B, rad, right perturbation R = R_hat Exp(dtheta))],
/// velocity with its covariance, and the bias-corrected body rates.
struct PoseWithCov {
  time::Ns stamp_ns = 0;
  bool valid = false;  ///< false until the estimator is initialised
  Eigen::Vector3d p_BinW = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_BtoW = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_BinW = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_BinB = Eigen::Vector3d::Zero();  ///< gyro minus bias estimate
  Eigen::Vector3d a_BinW = Eigen::Vector3d::Zero();  ///< R (f - b_a) + g
  Eigen::Matrix<double, 6, 6> cov_p_theta = Eigen::Matrix<double, 6, 6>::Identity();
  Eigen::Matrix3d cov_v = Eigen::Matrix3d::Identity();
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_a = Eigen::Vector3d::Zero();
  bool coasting = false;  ///< no radio update for longer than the coast threshold
};

}  // namespace nr5g::nav
