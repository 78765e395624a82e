#include "nr5g/robot_sim/config.hpp"

#include <string>

#include <gtest/gtest.h>

#include "nr5g/robot_sim/trajectory.hpp"

namespace nr5g::sim {
namespace {

using config::ConfigError;
using config::Node;

std::string error_of(const std::string& yaml) {
  try {
    const RobotSimConfig c = parse_robot_sim_config(Node::from_string(yaml, "test.yaml"));
    const Trajectory t(c);  // geometry checks happen when the path is built
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(RobotSimConfig, EmptyScenarioGivesDefaults) {
  const RobotSimConfig c = parse_robot_sim_config(Node::from_string("{}"));
  EXPECT_EQ(c.seed, 1u);
  EXPECT_EQ(c.imu.rate_hz, 200.0);
  EXPECT_EQ(c.wheel_odom.rate_hz, 50.0);
  EXPECT_EQ(c.ground_truth.rate_hz, 200.0);
  EXPECT_EQ(c.trajectory.max_speed_mps, 1.0);
  EXPECT_EQ(c.world.terrain_waves.size(), 4u);
}

TEST(RobotSimConfig, DefaultsFileMatchesBuiltInDefaults) {
  const Node root = Node::load_file(std::string(NR5G_SOURCE_DIR) + "/config/scenarios/robot_sim_defaults.yaml");
  const RobotSimConfig c = parse_robot_sim_config(root);
  root.check_unknown();  // the example holds only robot_sim keys
  const RobotSimConfig d;
  EXPECT_EQ(c.seed, 42u);
  EXPECT_EQ(c.world.field_x_min_m, d.world.field_x_min_m);
  EXPECT_EQ(c.world.barn_y_max_m, d.world.barn_y_max_m);
  ASSERT_EQ(c.world.terrain_waves.size(), d.world.terrain_waves.size());
  for (std::size_t i = 0; i < d.world.terrain_waves.size(); ++i) {
    EXPECT_EQ(c.world.terrain_waves[i].amplitude_m, d.world.terrain_waves[i].amplitude_m);
    EXPECT_EQ(c.world.terrain_waves[i].wavelength_m, d.world.terrain_waves[i].wavelength_m);
    EXPECT_EQ(c.world.terrain_waves[i].direction_deg, d.world.terrain_waves[i].direction_deg);
    EXPECT_EQ(c.world.terrain_waves[i].phase_deg, d.world.terrain_waves[i].phase_deg);
  }
  EXPECT_EQ(c.trajectory.weave_radius_m, d.trajectory.weave_radius_m);
  EXPECT_EQ(c.trajectory.left_corner_radius_m, d.trajectory.left_corner_radius_m);
  EXPECT_EQ(c.imu.gyroscope_random_walk, d.imu.gyroscope_random_walk);
  EXPECT_EQ(c.imu.accelerometer_bias_sigma0, d.imu.accelerometer_bias_sigma0);
  EXPECT_EQ(c.wheel_odom.turn_slip_per_radps, d.wheel_odom.turn_slip_per_radps);
  EXPECT_EQ(c.wheel_odom.w_sigma_radps, d.wheel_odom.w_sigma_radps);
  EXPECT_EQ(c.ground_truth.rate_hz, d.ground_truth.rate_hz);
}

TEST(RobotSimConfig, NegativeImuRateNamesKeyAndAllowedRange) {
  const std::string e = error_of("imu:\n  rate_hz: -5\n");
  EXPECT_NE(e.find("test.yaml: imu.rate_hz"), std::string::npos) << e;
  EXPECT_NE(e.find("allowed [1, 10000] Hz"), std::string::npos) << e;
}

TEST(RobotSimConfig, NegativeNoiseDensityIsRejected) {
  const std::string e = error_of("imu:\n  gyroscope_noise_density: -1e-4\n");
  EXPECT_NE(e.find("imu.gyroscope_noise_density"), std::string::npos) << e;
  EXPECT_NE(e.find("out of range"), std::string::npos) << e;
}

TEST(RobotSimConfig, UnknownKeyInImuSectionIsReported) {
  const std::string e = error_of("imu:\n  acclerometer_noise_density: 1e-3\n");
  EXPECT_NE(e.find("unknown key(s): imu.acclerometer_noise_density"), std::string::npos) << e;
}

TEST(RobotSimConfig, UnknownKeyInTerrainWaveIsReported) {
  const std::string e =
      error_of("world:\n  terrain:\n    waves:\n      - {amplitude_m: 0.1, wavelength_m: 30, phse_deg: 9}\n");
  EXPECT_NE(e.find("unknown key(s): world.terrain.waves[0].phse_deg"), std::string::npos) << e;
}

TEST(RobotSimConfig, WrongTypesAndBadIntervalsAreRejected) {
  EXPECT_NE(error_of("imu:\n  noise: maybe\n").find("imu.noise"), std::string::npos);
  EXPECT_NE(error_of("seed: -3\n").find("seed"), std::string::npos);
  EXPECT_NE(error_of("world:\n  field_x_m: [60, -60]\n").find("world.field_x_m"), std::string::npos);
  EXPECT_NE(error_of("world:\n  barn_x_m: [2, 6]\n").find("world.barn_x_m"), std::string::npos);
}

TEST(RobotSimConfig, PathThatDoesNotFitIsAConfigError) {
  EXPECT_NE(error_of("trajectory:\n  edge_margin_m: 8\n").find("trajectory.edge_margin_m"), std::string::npos);
  EXPECT_NE(error_of("trajectory:\n  right_corner_radius_m: 25\n").find("trajectory:"), std::string::npos);
}

TEST(RobotSimConfig, NoiseSwitchesAndSeedAreRead) {
  const RobotSimConfig c =
      parse_robot_sim_config(Node::from_string("seed: 7\nimu: {noise: false}\nwheel_odom: {noise: false}\n"));
  EXPECT_EQ(c.seed, 7u);
  EXPECT_FALSE(c.imu.noise);
  EXPECT_FALSE(c.wheel_odom.noise);
}

}  // namespace
}  // namespace nr5g::sim
