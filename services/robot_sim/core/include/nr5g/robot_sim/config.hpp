// robot_sim configuration: typed, with defaults, validated once from the
// scenario file. Keys, units and defaults: config/scenarios/robot_sim_defaults.yaml
// and docs/robot_sim.md.
#pragma once

#include <cstdint>
#include <vector>

#include "nr5g/common/config.hpp"
#include "nr5g/common/time.hpp"

namespace nr5g::sim {

/// One sinusoid of the terrain relief: A sin(k (x cos d + y sin d) + phase).
struct TerrainWave {
  double amplitude_m = 0.0;
  double wavelength_m = 50.0;
  double direction_deg = 0.0;
  double phase_deg = 0.0;
};

/// The default relief: total amplitude 0.5 m, wavelengths 25-80 m, slope <= 4.2 deg.
std::vector<TerrainWave> default_terrain_waves();

struct WorldConfig {
  double field_x_min_m = -60.0, field_x_max_m = 60.0;  ///< paper sec. 4: 120 x 90 m
  double field_y_min_m = -45.0, field_y_max_m = 45.0;
  double barn_x_min_m = -6.0, barn_x_max_m = 6.0;  ///< barn joining the two halves
  double barn_y_min_m = -8.0, barn_y_max_m = 8.0;
  bool terrain_enabled = true;
  bool terrain_zero_at_origin = true;  ///< offset h so that h(0, 0) = 0
  std::vector<TerrainWave> terrain_waves = default_terrain_waves();
};

struct TrajectoryConfig {
  double max_speed_mps = 1.0;           ///< Husky-like
  double max_accel_mps2 = 0.5;          ///< |longitudinal acceleration|
  double max_lateral_accel_mps2 = 0.3;  ///< curvature speed limit v^2 |kappa|
  double start_still_s = 5.0;           ///< standing still for IMU/heading initialisation
  double end_still_s = 2.0;
  double edge_margin_m = 3.0;           ///< the path must stay this far inside the field
  double right_corner_radius_m = 10.0;  ///< right half (solar panels): large-radius corners
  double left_corner_radius_m = 3.0;    ///< left half (open, fences): tight corners
  double transition_length_m = 4.0;     ///< clothoid length into and out of each corner
  double weave_amplitude_m = 1.0;       ///< gentle weave along the panel rows (0: none)
  double weave_half_period_m = 10.0;
  double weave_radius_m = 12.0;
};

struct ImuConfig {
  double rate_hz = 200.0;
  bool noise = true;
  // Continuous-time densities (Kalibr/OpenVINS convention), industrial MEMS grade.
  double accelerometer_noise_density = 1.0e-3;  ///< m/s^2/sqrt(Hz)
  double gyroscope_noise_density = 2.0e-4;      ///< rad/s/sqrt(Hz)
  double accelerometer_random_walk = 1.0e-4;    ///< m/s^3/sqrt(Hz)
  double gyroscope_random_walk = 2.0e-5;        ///< rad/s^2/sqrt(Hz)
  double accelerometer_bias_sigma0 = 0.02;      ///< m/s^2, initial (turn-on) bias 1-sigma
  double gyroscope_bias_sigma0 = 2.0e-3;        ///< rad/s
  time::Ns period_ns() const;
  /// Discrete white-noise sigma per sample: density * sqrt(rate).
  double accel_sigma_discrete() const;
  double gyro_sigma_discrete() const;
  /// Discrete bias random-walk sigma per step: rw / sqrt(rate).
  double accel_rw_sigma_discrete() const;
  double gyro_rw_sigma_discrete() const;
};

struct WheelOdomConfig {
  double rate_hz = 50.0;
  bool noise = true;
  double v_noise_mps = 0.01;          ///< white noise per sample, each velocity axis
  double w_noise_radps = 0.005;       ///< white noise per sample, each rate axis
  double slip_scale_mean = -0.01;     ///< OU mean of the v_x scale error (-1 %: wheels slip)
  double slip_scale_sigma = 0.02;     ///< OU stationary 1-sigma of the v_x scale error
  double slip_scale_tau_s = 10.0;     ///< OU correlation time
  double turn_slip_per_radps = 0.05;  ///< extra v_x loss per rad/s of |w_z| (skid steer)
  double yaw_scale_sigma = 0.02;      ///< OU 1-sigma of the w_z scale error (mean 0)
  double v_sigma_mps = 0.05;          ///< stated 1-sigma the consumer should assume
  double w_sigma_radps = 0.02;
  time::Ns period_ns() const;
};

struct GroundTruthConfig {
  double rate_hz = 200.0;
  time::Ns period_ns() const;
};

struct RobotSimConfig {
  uint64_t seed = 1;
  WorldConfig world;
  TrajectoryConfig trajectory;
  ImuConfig imu;
  WheelOdomConfig wheel_odom;
  GroundTruthConfig ground_truth;
};

/// Reads the top-level `seed` and the sections world, trajectory, imu,
/// wheel_odom, ground_truth (each optional: absent keys take the defaults
/// above). Calls check_unknown() on each section it reads, not on the root.
/// Throws config::ConfigError naming the key and the allowed range.
RobotSimConfig parse_robot_sim_config(const config::Node& scenario_root);

}  // namespace nr5g::sim
