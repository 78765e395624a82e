// IMU noise model shared by the EKF and the smoother: continuous-time
// densities (Kalibr/OpenVINS convention, the same keys as robot_sim's imu.*),
// validated at start-up (LIO-SAM's most common failure is zero or nonsense
// noise parameters turning into NaN later).
#pragma once

#include "nr5g/common/config.hpp"

namespace nr5g::nav {

struct ImuNoise {
  double accelerometer_noise_density = 1.0e-3;  ///< m/s^2/sqrt(Hz)
  double gyroscope_noise_density = 2.0e-4;      ///< rad/s/sqrt(Hz)
  double accelerometer_random_walk = 1.0e-4;    ///< m/s^3/sqrt(Hz)
  double gyroscope_random_walk = 2.0e-5;        ///< rad/s^2/sqrt(Hz)
  double accelerometer_bias_sigma0 = 0.02;      ///< m/s^2, initial bias 1-sigma
  double gyroscope_bias_sigma0 = 2.0e-3;        ///< rad/s
};

/// Reads the keys above from `section` (a `pose_fusion` or `factor_graph`
/// map), each optional; values must be positive and physically plausible
/// (e.g. accelerometer density in [1e-6, 1] m/s^2/sqrt(Hz)); otherwise a
/// ConfigError naming the key and the allowed range.
ImuNoise parse_imu_noise(const config::Node& section);

}  // namespace nr5g::nav
