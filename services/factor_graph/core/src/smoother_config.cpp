#include "nr5g/factor_graph/smoother_config.hpp"

namespace nr5g::factor_graph {

SmootherConfig parse_smoother_config(const config::Node& root) {
  const config::Node s = root.child_or_empty("factor_graph");
  SmootherConfig c;
  c.imu = nav::parse_imu_noise(s);
  if (s.has("antenna_lever_arm_m")) {
    const auto v = s.numbers("antenna_lever_arm_m", 3, -10.0, 10.0, "m");
    c.p_AinB = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  c.coupling = s.pick("coupling", {{"tight", Coupling::Tight}, {"loose", Coupling::Loose}}, c.coupling);
  c.rssi_policy =
      s.pick("rssi_policy", {{"weighted", RssiPolicy::Weighted}, {"swap", RssiPolicy::Swap}}, c.rssi_policy);
  c.window_size = static_cast<int>(s.integer("window_size", 2, 200, c.window_size));
  c.max_iterations = static_cast<int>(s.integer("max_iterations", 1, 100, c.max_iterations));
  c.robust_loss =
      s.pick("robust_loss", {{"huber", RobustLoss::Huber}, {"cauchy", RobustLoss::Cauchy}, {"none", RobustLoss::None}},
             c.robust_loss);
  c.robust_scale = s.number("robust_scale", 0.1, 100.0, c.robust_scale, "sigma");
  c.use_odometry = s.flag("use_odometry", c.use_odometry);
  c.nonholonomic = s.flag("nonholonomic", c.nonholonomic);
  c.nonholonomic_sigma_mps = s.number("nonholonomic_sigma_mps", 1e-4, 10.0, c.nonholonomic_sigma_mps, "m/s");
  c.odom_sigma_scale = s.number("odom_sigma_scale", 0.01, 100.0, c.odom_sigma_scale);
  c.odom_max_age_s = s.number("odom_max_age_s", 0.0, 1.0, c.odom_max_age_s, "s");
  c.odom_period_s = s.number("odom_period_s", 0.0, 10.0, c.odom_period_s, "s");
  c.coast_after_s = s.number("coast_after_s", 0.05, 60.0, c.coast_after_s, "s");
  c.coast_keyframe_period_s = s.number("coast_keyframe_period_s", 0.01, 10.0, c.coast_keyframe_period_s, "s");
  c.max_imu_gap_s = s.number("max_imu_gap_s", 0.01, 60.0, c.max_imu_gap_s, "s");
  c.gap_noise_scale = s.number("gap_noise_scale", 1.0, 1e4, c.gap_noise_scale);
  c.rssi_max_dt_s = s.number("rssi_max_dt_s", 0.0, 5.0, c.rssi_max_dt_s, "s");
  c.rssi_gate_probability = s.number("rssi_gate_probability", 0.9, 1.0 - 1e-12, c.rssi_gate_probability);
  c.init_settle_s = s.number("init_settle_s", 0.0, 60.0, c.init_settle_s, "s");
  c.prior_sigma_scale = s.number("prior_sigma_scale", 1.0, 100.0, c.prior_sigma_scale);
  c.mlat_antenna_z_m = s.number("mlat_antenna_z_m", -1e4, 1e4, c.mlat_antenna_z_m, "m");
  c.mlat_antenna_z_sigma_m = s.number("mlat_antenna_z_sigma_m", 1e-3, 1e4, c.mlat_antenna_z_sigma_m, "m");
  const config::Node nm = s.child_or_empty("nlos_mixture");
  c.nlos_mixture.enabled = nm.flag("enabled", c.nlos_mixture.enabled);
  c.nlos_mixture.excess_mean_m = nm.number("excess_mean_m", 0.0, 1e4, c.nlos_mixture.excess_mean_m, "m");
  c.nlos_mixture.excess_sigma_m = nm.number("excess_sigma_m", 0.01, 1e4, c.nlos_mixture.excess_sigma_m, "m");
  nm.check_unknown();
  c.nlos_weighting = nav::parse_nlos_weighting(s.child_or_empty("nlos_weighting"), c.nlos_weighting);
  if (c.nlos_weighting.enabled && c.nlos_mixture.enabled)
    throw config::ConfigError(s.where("nlos_weighting") +
                              ": nlos_weighting and nlos_mixture are two treatments of one score; enable one");
  s.check_unknown();
  // The start-up EKF takes the pose_fusion section (its own keys and defaults).
  c.init_ekf = nav::parse_ekf_config(root);
  return c;
}

}  // namespace nr5g::factor_graph
