#include "nr5g/nav/imu_noise.hpp"

namespace nr5g::nav {

ImuNoise parse_imu_noise(const config::Node& s) {
  ImuNoise n;
  // Ranges: from a navigation-grade unit (lower bounds) to a very poor MEMS
  // (upper bounds); zero is refused (it makes the information matrix singular).
  n.accelerometer_noise_density =
      s.number("accelerometer_noise_density", 1e-6, 1.0, n.accelerometer_noise_density, "m/s^2/sqrt(Hz)");
  n.gyroscope_noise_density =
      s.number("gyroscope_noise_density", 1e-7, 0.1, n.gyroscope_noise_density, "rad/s/sqrt(Hz)");
  n.accelerometer_random_walk =
      s.number("accelerometer_random_walk", 1e-8, 0.1, n.accelerometer_random_walk, "m/s^3/sqrt(Hz)");
  n.gyroscope_random_walk = s.number("gyroscope_random_walk", 1e-9, 0.01, n.gyroscope_random_walk, "rad/s^2/sqrt(Hz)");
  n.accelerometer_bias_sigma0 = s.number("accelerometer_bias_sigma0", 1e-5, 2.0, n.accelerometer_bias_sigma0, "m/s^2");
  n.gyroscope_bias_sigma0 = s.number("gyroscope_bias_sigma0", 1e-6, 0.5, n.gyroscope_bias_sigma0, "rad/s");
  return n;
}

}  // namespace nr5g::nav
