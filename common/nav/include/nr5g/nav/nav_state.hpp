// The inertial navigation state and its one-step IMU propagation with the
// error-state covariance, shared by the EKF's predict and the smoother's
// 200 Hz output path (docs/estimation.md, "Propagation").
//
// Error state (15): [dtheta (B, right perturbation), dp (W), dv (W), db_g, db_a].
#pragma once

#include <Eigen/Core>

#include "nr5g/common/time.hpp"
#include "nr5g/nav/imu_noise.hpp"
#include "nr5g/nav/measurements.hpp"
#include "nr5g/nav/samples.hpp"

namespace nr5g::nav {

using Vec15 = Eigen::Matrix<double, 15, 1>;
using Mat15 = Eigen::Matrix<double, 15, 15>;

/// Offsets of the error-state blocks.
enum : int { kTh = 0, kP = 3, kV = 6, kBg = 9, kBa = 12, kErrDim = 15 };

struct NavState {
  Eigen::Matrix3d R_BtoW = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_BinW = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_BinW = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_a = Eigen::Vector3d::Zero();
};

// gravity_W(): samples.hpp (the one value, shared with robot_sim).

/// x (+) dx on the error-state convention above.
NavState boxplus(const NavState& x, const Vec15& dx);

/// First-order transition of the error state over one step: attitude at
/// mid-interval Rm, bias-corrected specific force acc and rate w (B).
Mat15 error_transition(const Eigen::Matrix3d& Rm, const Eigen::Vector3d& acc, const Eigen::Vector3d& w, double dt);
/// Discrete process noise of one step (white noise scaled by noise_scale^2,
/// bias random walks unscaled).
Mat15 process_noise(double dt, const ImuNoise& noise, double noise_scale = 1.0);

/// One step from IMU sample 0 to sample 1 over dt seconds. Mean: gyro
/// midpoint rotation, trapezoidal velocity, position exact for a linear
/// a_W(t). Covariance (if P): first-order discrete transition and the
/// continuous white-noise and random-walk densities of `noise`, scaled by
/// noise_scale^2 (the IMU-gap policy inflates it).
void propagate(NavState& x, Mat15* P, const Eigen::Vector3d& f0_B, const Eigen::Vector3d& w0_B,
               const Eigen::Vector3d& f1_B, const Eigen::Vector3d& w1_B, double dt, const ImuNoise& noise,
               double noise_scale = 1.0);

/// The estimator output for state x with error covariance P at `stamp_ns`,
/// with rates and acceleration from the latest IMU sample (bias-corrected).
/// Shared by the EKF and the smoother's 200 Hz output.
PoseWithCov make_pose(time::Ns stamp_ns, const NavState& x, const Mat15& P, const nav::ImuSample& imu);

}  // namespace nr5g::nav
