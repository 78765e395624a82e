#include "nr5g/nav/ekf_config.hpp"

namespace nr5g::nav {

EkfConfig parse_ekf_config(const config::Node& root) {
  const config::Node s = root.child_or_empty("pose_fusion");
  EkfConfig c;
  c.imu = parse_imu_noise(s);
  if (s.has("antenna_lever_arm_m")) {
    const auto v = s.numbers("antenna_lever_arm_m", 3, -10.0, 10.0, "m");
    c.p_AinB = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  c.gate_probability = s.number("gate_probability", 0.9, 1.0, c.gate_probability);
  c.max_consecutive_fix_rejects =
      static_cast<int>(s.integer("max_consecutive_fix_rejects", 1, 10000, c.max_consecutive_fix_rejects));
  c.max_fix_latency_s = s.number("max_fix_latency_s", 0.0, 10.0, c.max_fix_latency_s, "s");
  c.max_fix_extrapolation_s = s.number("max_fix_extrapolation_s", 0.0, 5.0, c.max_fix_extrapolation_s, "s");
  c.checkpoint_every_imu = static_cast<int>(s.integer("checkpoint_every_imu", 1, 10000, c.checkpoint_every_imu));
  c.coast_after_s = s.number("coast_after_s", 0.0, 3600.0, c.coast_after_s, "s");
  c.diverged_sigma_m = s.number("diverged_sigma_m", 1e-3, 1e6, c.diverged_sigma_m, "m");
  c.diverged_after_rejects = static_cast<int>(s.integer("diverged_after_rejects", 1, 10000, c.diverged_after_rejects));
  c.use_odometry = s.flag("use_odometry", c.use_odometry);
  c.nonholonomic = s.flag("nonholonomic", c.nonholonomic);
  c.nonholonomic_sigma_mps = s.number("nonholonomic_sigma_mps", 1e-4, 10.0, c.nonholonomic_sigma_mps, "m/s");
  c.odom_sigma_scale = s.number("odom_sigma_scale", 0.01, 100.0, c.odom_sigma_scale);
  c.odom_period_s = s.number("odom_period_s", 0.0, 10.0, c.odom_period_s, "s");
  c.use_gravity = s.flag("use_gravity", c.use_gravity);
  c.gravity_sigma_mps2 = s.number("gravity_sigma_mps2", 1e-3, 10.0, c.gravity_sigma_mps2, "m/s^2");
  c.gravity_max_deviation_mps2 =
      s.number("gravity_max_deviation_mps2", 1e-3, 10.0, c.gravity_max_deviation_mps2, "m/s^2");
  c.gravity_max_rate_radps = s.number("gravity_max_rate_radps", 1e-3, 10.0, c.gravity_max_rate_radps, "rad/s");
  c.gravity_period_s = s.number("gravity_period_s", 0.0, 10.0, c.gravity_period_s, "s");
  c.gravity_max_speed_mps = s.number("gravity_max_speed_mps", 0.0, 100.0, c.gravity_max_speed_mps, "m/s");
  c.use_zero_rate = s.flag("use_zero_rate", c.use_zero_rate);
  c.zero_rate_max_odom_rate_radps =
      s.number("zero_rate_max_odom_rate_radps", 0.0, 10.0, c.zero_rate_max_odom_rate_radps, "rad/s");
  c.level_samples = static_cast<int>(s.integer("level_samples", 1, 100000, c.level_samples));
  c.heading_init_max_sigma_rad = s.number("heading_init_max_sigma_rad", 1e-3, 3.0, c.heading_init_max_sigma_rad, "rad");
  c.heading_min_speed_mps = s.number("heading_min_speed_mps", 0.01, 10.0, c.heading_min_speed_mps, "m/s");
  c.initial_yaw_sigma_rad = s.number("initial_yaw_sigma_rad", 1e-3, 10.0, c.initial_yaw_sigma_rad, "rad");
  c.heading_min_sigma_rad = s.number("heading_min_sigma_rad", 1e-4, 1.0, c.heading_min_sigma_rad, "rad");
  if (s.has("initial_yaw_rad")) c.initial_yaw_rad = s.number("initial_yaw_rad", -7.0, 7.0, "rad");
  c.initial_velocity_sigma_mps =
      s.number("initial_velocity_sigma_mps", 1e-3, 100.0, c.initial_velocity_sigma_mps, "m/s");
  c.max_imu_gap_s = s.number("max_imu_gap_s", 0.01, 60.0, c.max_imu_gap_s, "s");
  c.gap_noise_scale = s.number("gap_noise_scale", 1.0, 1e4, c.gap_noise_scale);
  c.two_d_mode = s.flag("two_d_mode", c.two_d_mode);
  c.two_d_z_m = s.number("two_d_z_m", -1e4, 1e4, c.two_d_z_m, "m");
  c.two_d_z_sigma_m = s.number("two_d_z_sigma_m", 1e-3, 100.0, c.two_d_z_sigma_m, "m");
  c.two_d_vz_sigma_mps = s.number("two_d_vz_sigma_mps", 1e-3, 100.0, c.two_d_vz_sigma_mps, "m/s");
  s.check_unknown();
  return c;
}

}  // namespace nr5g::nav
