// Skid-steer wheel odometry model: body twist with white noise, a slowly
// varying scale error on v_x (Ornstein-Uhlenbeck, wheel slip), extra slip
// proportional to |w_z| on turns, and an OU scale error on w_z.
#pragma once

#include <cstdint>
#include <random>

#include "nr5g/robot_sim/config.hpp"
#include "nr5g/robot_sim/samples.hpp"

namespace nr5g::sim {

/// The error-free odometry of a truth sample: v_B = R_BtoW^T v_BinW, w_B = w_BinB.
OdomSample ideal_odom(const TruthSample& truth, const WheelOdomConfig& cfg);

class WheelOdomModel {
 public:
  WheelOdomModel(const WheelOdomConfig& cfg, uint64_t stream_seed);
  /// One measurement; the OU states advance by one period afterwards.
  OdomSample measure(const TruthSample& truth);
  double slip_scale() const { return slip_; }
  double yaw_scale() const { return yaw_; }

 private:
  WheelOdomConfig cfg_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  double slip_ = 0.0;  ///< current v_x scale error (OU)
  double yaw_ = 0.0;   ///< current w_z scale error (OU)
  double phi_ = 0.0;   ///< OU decay per period
};

}  // namespace nr5g::sim
