// EKF measurement models: residual z - h(x), Jacobian H = dh/d(error state)
// and noise R. One function per measurement kind; the Ekf gates each with
// chi^2 and calls its one update routine. The Jacobians are pinned against
// numeric differences in tests/nav/ekf_test.cpp (EkfModels.*).
#pragma once

#include <Eigen/Core>

#include "nr5g/nav/measurements.hpp"
#include "nr5g/nav/nav_state.hpp"

namespace nr5g::nav {

struct Linearized {
  Eigen::VectorXd r;  ///< z - h(x_hat)
  Eigen::MatrixXd H;  ///< d h / d dx, rows x 15
  Eigen::MatrixXd R;  ///< measurement covariance
};

/// Absolute position at `dt_s` after the state's stamp, of the point
/// (antenna: p + R p_AinB, base: p), x, y only if fix.planar. A fix from
/// the past (dt_s < 0) is predicted back to second order with the latest
/// bias-corrected body rate w_B and world acceleration a_W (held constant
/// over dt): p + v dt + a dt²/2 + R Exp(w dt) p_AinB.
Linearized position_model(const NavState& x, const PositionFix& fix, const Eigen::Vector3d& p_AinB, double dt_s,
                          const Eigen::Vector3d& w_B = Eigen::Vector3d::Zero(),
                          const Eigen::Vector3d& a_W = Eigen::Vector3d::Zero());

/// Wheel odometry body velocity v_B = R^T v. nonholonomic: measures
/// (v_x, 0, 0) with sigma (v_sigma, nh_sigma, nh_sigma) instead of v_B.
Linearized body_velocity_model(const NavState& x, const Eigen::Vector3d& v_B, double v_sigma, bool nonholonomic,
                               double nh_sigma);

/// Gravity direction from a 6-axis IMU at (near) rest: f_B = R^T (0, 0, g) + b_a.
/// Observes roll and pitch (and the horizontal accelerometer bias), not yaw.
Linearized gravity_model(const NavState& x, const Eigen::Vector3d& f_B, double sigma_mps2);

/// Zero angular rate at rest: the gyro's mean rate w_B measures b_g
/// (r = w_B - b_g, H = I on b_g), sigma per axis.
Linearized zero_rate_model(const NavState& x, const Eigen::Vector3d& w_B, double sigma_radps);

}  // namespace nr5g::nav
