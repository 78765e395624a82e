// IMU error model: truth + bias + white noise, bias as a random walk
// (discrete sigmas from continuous densities; docs/robot_sim.md).
#pragma once

#include <cstdint>
#include <random>

#include "nr5g/robot_sim/config.hpp"
#include "nr5g/robot_sim/samples.hpp"

namespace nr5g::sim {

/// The error-free IMU reading of a truth sample: f_B = R_BtoW^T (a_BinW - g_W)
/// (paper Eq. 6), w_B = w_BinB.
ImuSample ideal_imu(const TruthSample& truth);

class ImuModel {
 public:
  ImuModel(const ImuConfig& cfg, uint64_t stream_seed);
  /// One measurement at truth.stamp_ns; then the biases take one random-walk step.
  ImuSample measure(const TruthSample& truth);
  const Eigen::Vector3d& accel_bias() const { return b_a_; }
  const Eigen::Vector3d& gyro_bias() const { return b_g_; }

 private:
  Eigen::Vector3d gauss3();
  ImuConfig cfg_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Eigen::Vector3d b_a_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_g_ = Eigen::Vector3d::Zero();
};

}  // namespace nr5g::sim
