#include "nr5g/robot_sim/config.hpp"

#include <cmath>
#include <limits>
#include <string>

namespace nr5g::sim {
namespace {

using config::ConfigError;
using config::Node;

time::Ns period_from_rate(double rate_hz) { return static_cast<time::Ns>(std::llround(1e9 / rate_hz)); }

void read_interval(const Node& n, const std::string& key, double& lo, double& hi) {
  if (!n.has(key)) {
    n.ignore(key);
    return;
  }
  const std::vector<double> v = n.numbers(key, 2, -1e5, 1e5, "m");
  if (!(v[0] < v[1])) throw ConfigError(n.where(key) + ": must be [min, max] with min < max");
  lo = v[0];
  hi = v[1];
}

WorldConfig parse_world(const Node& n) {
  WorldConfig w;
  read_interval(n, "field_x_m", w.field_x_min_m, w.field_x_max_m);
  read_interval(n, "field_y_m", w.field_y_min_m, w.field_y_max_m);
  read_interval(n, "barn_x_m", w.barn_x_min_m, w.barn_x_max_m);
  read_interval(n, "barn_y_m", w.barn_y_min_m, w.barn_y_max_m);
  // The start point (origin of W) is inside the barn, the barn inside the field.
  if (!(w.barn_x_min_m < 0.0 && w.barn_x_max_m > 0.0 && w.barn_y_min_m < 0.0 && w.barn_y_max_m > 0.0))
    throw ConfigError(n.where("barn_x_m") + ": the barn must contain the start point (0, 0) strictly");
  if (!(w.field_x_min_m < w.barn_x_min_m && w.field_x_max_m > w.barn_x_max_m && w.field_y_min_m < w.barn_y_min_m &&
        w.field_y_max_m > w.barn_y_max_m))
    throw ConfigError(n.where("field_x_m") + ": the field must contain the barn");

  const Node t = n.child_or_empty("terrain");
  w.terrain_enabled = t.flag("enabled", w.terrain_enabled);
  w.terrain_zero_at_origin = t.flag("zero_at_origin", w.terrain_zero_at_origin);
  if (t.has("waves")) {
    w.terrain_waves.clear();
    for (const Node& wn : t.list("waves")) {
      TerrainWave tw;
      tw.amplitude_m = wn.number("amplitude_m", 0.0, 10.0, "m");
      tw.wavelength_m = wn.number("wavelength_m", 1.0, 10000.0, "m");
      tw.direction_deg = wn.number("direction_deg", -360.0, 360.0, tw.direction_deg, "deg");
      tw.phase_deg = wn.number("phase_deg", -360.0, 360.0, tw.phase_deg, "deg");
      w.terrain_waves.push_back(tw);
    }
  } else {
    t.ignore("waves");
  }
  return w;
}

TrajectoryConfig parse_trajectory(const Node& n) {
  TrajectoryConfig c;
  c.max_speed_mps = n.number("max_speed_mps", 0.05, 5.0, c.max_speed_mps, "m/s");
  c.max_accel_mps2 = n.number("max_accel_mps2", 0.01, 5.0, c.max_accel_mps2, "m/s^2");
  c.max_lateral_accel_mps2 = n.number("max_lateral_accel_mps2", 0.01, 5.0, c.max_lateral_accel_mps2, "m/s^2");
  c.start_still_s = n.number("start_still_s", 0.0, 3600.0, c.start_still_s, "s");
  c.end_still_s = n.number("end_still_s", 0.0, 3600.0, c.end_still_s, "s");
  c.edge_margin_m = n.number("edge_margin_m", 0.0, 50.0, c.edge_margin_m, "m");
  c.right_corner_radius_m = n.number("right_corner_radius_m", 1.0, 30.0, c.right_corner_radius_m, "m");
  c.left_corner_radius_m = n.number("left_corner_radius_m", 1.0, 30.0, c.left_corner_radius_m, "m");
  c.transition_length_m = n.number("transition_length_m", 0.0, 30.0, c.transition_length_m, "m");
  c.weave_amplitude_m = n.number("weave_amplitude_m", 0.0, 5.0, c.weave_amplitude_m, "m");
  c.weave_half_period_m = n.number("weave_half_period_m", 4.0, 50.0, c.weave_half_period_m, "m");
  c.weave_radius_m = n.number("weave_radius_m", 2.0, 200.0, c.weave_radius_m, "m");
  return c;
}

ImuConfig parse_imu(const Node& n) {
  ImuConfig c;
  c.rate_hz = n.number("rate_hz", 1.0, 10000.0, c.rate_hz, "Hz");
  c.noise = n.flag("noise", c.noise);
  c.accelerometer_noise_density =
      n.number("accelerometer_noise_density", 0.0, 1.0, c.accelerometer_noise_density, "m/s^2/sqrt(Hz)");
  c.gyroscope_noise_density =
      n.number("gyroscope_noise_density", 0.0, 1.0, c.gyroscope_noise_density, "rad/s/sqrt(Hz)");
  c.accelerometer_random_walk =
      n.number("accelerometer_random_walk", 0.0, 1.0, c.accelerometer_random_walk, "m/s^3/sqrt(Hz)");
  c.gyroscope_random_walk = n.number("gyroscope_random_walk", 0.0, 1.0, c.gyroscope_random_walk, "rad/s^2/sqrt(Hz)");
  c.accelerometer_bias_sigma0 = n.number("accelerometer_bias_sigma0", 0.0, 2.0, c.accelerometer_bias_sigma0, "m/s^2");
  c.gyroscope_bias_sigma0 = n.number("gyroscope_bias_sigma0", 0.0, 0.5, c.gyroscope_bias_sigma0, "rad/s");
  return c;
}

WheelOdomConfig parse_wheel_odom(const Node& n) {
  WheelOdomConfig c;
  c.rate_hz = n.number("rate_hz", 1.0, 1000.0, c.rate_hz, "Hz");
  c.noise = n.flag("noise", c.noise);
  c.v_noise_mps = n.number("v_noise_mps", 0.0, 1.0, c.v_noise_mps, "m/s");
  c.w_noise_radps = n.number("w_noise_radps", 0.0, 1.0, c.w_noise_radps, "rad/s");
  c.slip_scale_mean = n.number("slip_scale_mean", -0.5, 0.5, c.slip_scale_mean);
  c.slip_scale_sigma = n.number("slip_scale_sigma", 0.0, 0.5, c.slip_scale_sigma);
  c.slip_scale_tau_s = n.number("slip_scale_tau_s", 0.01, 1e4, c.slip_scale_tau_s, "s");
  c.turn_slip_per_radps = n.number("turn_slip_per_radps", 0.0, 2.0, c.turn_slip_per_radps, "1/(rad/s)");
  c.yaw_scale_sigma = n.number("yaw_scale_sigma", 0.0, 0.5, c.yaw_scale_sigma);
  c.v_sigma_mps = n.number("v_sigma_mps", 1e-6, 10.0, c.v_sigma_mps, "m/s");
  c.w_sigma_radps = n.number("w_sigma_radps", 1e-6, 10.0, c.w_sigma_radps, "rad/s");
  return c;
}

}  // namespace

std::vector<TerrainWave> default_terrain_waves() {
  // Sum of amplitudes 0.5 m; slope bound sum(A 2 pi / lambda) = 0.073 (4.2 deg).
  return {{0.20, 80.0, 20.0, 30.0}, {0.15, 45.0, 110.0, 75.0}, {0.10, 25.0, 60.0, 140.0}, {0.05, 30.0, 150.0, 200.0}};
}

time::Ns ImuConfig::period_ns() const { return period_from_rate(rate_hz); }
double ImuConfig::accel_sigma_discrete() const { return accelerometer_noise_density * std::sqrt(rate_hz); }
double ImuConfig::gyro_sigma_discrete() const { return gyroscope_noise_density * std::sqrt(rate_hz); }
double ImuConfig::accel_rw_sigma_discrete() const { return accelerometer_random_walk / std::sqrt(rate_hz); }
double ImuConfig::gyro_rw_sigma_discrete() const { return gyroscope_random_walk / std::sqrt(rate_hz); }
time::Ns WheelOdomConfig::period_ns() const { return period_from_rate(rate_hz); }
time::Ns GroundTruthConfig::period_ns() const { return period_from_rate(rate_hz); }

RobotSimConfig parse_robot_sim_config(const config::Node& root) {
  RobotSimConfig c;
  c.seed =
      static_cast<uint64_t>(root.integer("seed", 0, std::numeric_limits<int64_t>::max(), static_cast<int64_t>(c.seed)));

  const Node world = root.child_or_empty("world");
  c.world = parse_world(world);
  world.check_unknown();

  const Node traj = root.child_or_empty("trajectory");
  c.trajectory = parse_trajectory(traj);
  traj.check_unknown();

  const Node imu = root.child_or_empty("imu");
  c.imu = parse_imu(imu);
  imu.check_unknown();

  const Node odom = root.child_or_empty("wheel_odom");
  c.wheel_odom = parse_wheel_odom(odom);
  odom.check_unknown();

  const Node gt = root.child_or_empty("ground_truth");
  c.ground_truth.rate_hz = gt.number("rate_hz", 1.0, 10000.0, c.ground_truth.rate_hz, "Hz");
  gt.check_unknown();
  return c;
}

}  // namespace nr5g::sim
