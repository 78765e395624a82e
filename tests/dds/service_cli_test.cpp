// A bad configuration stops a service with a message naming the key; exit 2.
#include <fstream>

#include <gtest/gtest.h>

#include "process.hpp"

namespace {

// smoke with one section changed: every process parses the whole scenario
// (pipeline::RunConfig), so the rest must be a complete one.
std::string scenario_with(const std::string& name, const std::string& extra) {
  const std::string path = testing::TempDir() + "/" + name + ".yaml";
  std::ofstream(path) << "base: " << NR5G_SOURCE_DIR << "/config/scenarios/smoke.yaml\nname: " << name << "\n" << extra;
  return path;
}

}  // namespace

TEST(ServiceConfig, RobotSimRejectsNegativeImuRateNamingTheKey) {
  const auto path = scenario_with("bad_rate", "imu:\n  rate_hz: -5\n");
  const auto [code, out] = nr5g::test::run({nr5g::test::bin("robot_sim"), "--scenario", path, "--domain", "123"});
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("imu.rate_hz"), std::string::npos) << out;
  EXPECT_NE(out.find("out of range"), std::string::npos) << out;
}

TEST(ServiceConfig, RobotSimRejectsUnknownKeyNamingIt) {
  const auto path = scenario_with("bad_key", "wheel_odom:\n  rate_hzz: 50\n");
  const auto [code, out] = nr5g::test::run({nr5g::test::bin("robot_sim"), "--scenario", path, "--domain", "123"});
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("wheel_odom.rate_hzz"), std::string::npos) << out;
}

// A typo in another stage's section stops this process too, naming it.
TEST(ServiceConfig, RobotSimRejectsATypoInTheReceiversSection) {
  const auto path = scenario_with("bad_rx_key", "ue_receiver:\n  min_gnbz: 3\n");
  const auto [code, out] = nr5g::test::run({nr5g::test::bin("robot_sim"), "--scenario", path, "--domain", "123"});
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("ue_receiver.min_gnbz"), std::string::npos) << out;
}

TEST(ServiceConfig, MissingScenarioFileIsNamed) {
  const auto [code, out] =
      nr5g::test::run({nr5g::test::bin("evaluator"), "--scenario", "/nonexistent/s.yaml", "--domain", "123"});
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("/nonexistent/s.yaml: cannot open"), std::string::npos) << out;
}

TEST(ServiceConfig, UnknownProfileIsRejectedByTheCommandLine) {
  const auto [code, out] = nr5g::test::run({nr5g::test::bin("robot_sim"), "--profile", "fastest"});
  EXPECT_NE(code, 0) << out;
  EXPECT_NE(out.find("fastest"), std::string::npos) << out;
}

TEST(ServiceConfig, BadDdsProfileFileIsNamed) {
  const auto [code, out] = nr5g::test::run(
      {nr5g::test::bin("robot_sim"), "--scenario", "smoke", "--dds-profiles", "/nonexistent/p.xml", "--domain", "123"});
  EXPECT_EQ(code, 3) << out;
  EXPECT_NE(out.find("/nonexistent/p.xml"), std::string::npos) << out;
}
