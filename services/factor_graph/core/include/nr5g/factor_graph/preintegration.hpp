// On-manifold IMU preintegration (Forster et al. 2017; paper sec. 3.3.3,
// Eqs. 7-9) between two keyframes i and j, with the bias Jacobians, the
// covariance of the preintegrated noise and the bias random walk.
//
// Error state and residual order (as nav::NavState):
//   [dtheta (3), dp (3), dv (3), db_g (3), db_a (3)].
// Mean: gyro-midpoint rotation, trapezoidal velocity, position exact for a
// linear acceleration; covariance and Jacobians by the first-order transition
// shared with the EKF (nav::error_transition without gravity).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "nr5g/nav/imu_noise.hpp"
#include "nr5g/nav/nav_state.hpp"

namespace nr5g::factor_graph {

using nav::Mat15;
using nav::NavState;

class Preintegration {
 public:
  Preintegration(const nav::ImuNoise& noise, const Eigen::Vector3d& b_g, const Eigen::Vector3d& b_a);

  /// One step between two IMU readings dt seconds apart (f in B, m/s^2; w in B,
  /// rad/s). noise_scale multiplies the white-noise sigmas (IMU-gap policy).
  void integrate(double dt, const Eigen::Vector3d& f0, const Eigen::Vector3d& w0, const Eigen::Vector3d& f1,
                 const Eigen::Vector3d& w1, double noise_scale = 1.0);
  /// Re-integrates every stored step about a new bias linearisation point.
  void repropagate(const Eigen::Vector3d& b_g, const Eigen::Vector3d& b_a);

  double dt() const { return dt_; }
  const Eigen::Matrix3d& dR() const { return dR_; }
  const Eigen::Vector3d& dp() const { return dp_; }
  const Eigen::Vector3d& dv() const { return dv_; }
  const Mat15& covariance() const { return cov_; }
  /// d[dtheta, dp, dv] / d[b_g, b_a] at the linearisation point (9 x 6).
  Eigen::Matrix<double, 9, 6> bias_jacobian() const { return jac_.block<9, 6>(0, 9); }
  const Eigen::Vector3d& b_g_lin() const { return bg_; }
  const Eigen::Vector3d& b_a_lin() const { return ba_; }

  /// First-order bias-corrected deltas.
  Eigen::Matrix3d dR_corrected(const Eigen::Vector3d& b_g) const;
  Eigen::Vector3d dp_corrected(const Eigen::Vector3d& b_g, const Eigen::Vector3d& b_a) const;
  Eigen::Vector3d dv_corrected(const Eigen::Vector3d& b_g, const Eigen::Vector3d& b_a) const;

  /// State at j from the state at i (biases of i carried over).
  NavState predict(const NavState& x_i) const;

 private:
  struct Step {
    double dt;
    Eigen::Vector3d f0, w0, f1, w1;
    double noise_scale;
  };
  void reset();
  void step(const Step& s);

  nav::ImuNoise noise_;
  Eigen::Vector3d bg_, ba_;
  std::vector<Step> steps_;
  double dt_ = 0.0;
  Eigen::Matrix3d dR_;
  Eigen::Vector3d dp_, dv_;
  Mat15 cov_, jac_;
};

}  // namespace nr5g::factor_graph
