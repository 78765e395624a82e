// robot_sim --replay publishes exported CSV logs; the recorded ground truth
// equals the batch runner's.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "process.hpp"

namespace {
std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  std::string l;
  while (std::getline(in, l)) out.push_back(l);
  return out;
}
}  // namespace

TEST(Replay, RobotSimReplaysExportedLogsIntoTheSameGroundTruth) {
  const std::string dir = testing::TempDir() + "/replay_test";
  std::filesystem::remove_all(dir);
  // smoke cut to 8 s keeps the export small.
  const std::string scenario = dir + "/short.yaml";
  std::filesystem::create_directories(dir);
  {
    std::ifstream in(std::string(NR5G_SOURCE_DIR) + "/config/scenarios/smoke.yaml");
    std::ofstream outf(scenario);
    std::string l;
    while (std::getline(in, l)) {
      if (l.rfind("name:", 0) == 0) l = "name: short";
      if (l.rfind("duration_s:", 0) == 0) l = "duration_s: 8";
      outf << l << "\n";
    }
  }
  auto [code, out] = nr5g::test::run({nr5g::test::bin("batch_runner"), "-s", scenario, "-o", dir + "/batch"});
  ASSERT_EQ(code, 0) << out;
  // Replay needs the logs; export them with the same cut.
  std::tie(code, out) = nr5g::test::run(
      {nr5g::test::bin("batch_runner"), "-s", scenario, "-o", dir + "/batch", "--export-csv", dir + "/logs"});
  ASSERT_EQ(code, 0) << out;
  ASSERT_TRUE(std::filesystem::exists(dir + "/logs/short/imu.csv")) << out;

  nr5g::test::Process rec(
      {nr5g::test::bin("evaluator"), "--scenario", scenario, "--out", dir + "/dds", "--domain", "127"});
  std::tie(code, out) =
      nr5g::test::run({nr5g::test::bin("robot_sim"), "--scenario", scenario, "--replay", dir + "/logs/short", "--rate",
                       "10", "--wait", "nr5g/ground_truth:1", "--domain", "127"},
                      {}, std::chrono::seconds(60));
  ASSERT_EQ(code, 0) << out;
  rec.signal(SIGINT);
  ASSERT_EQ(rec.wait(std::chrono::seconds(20)), 0) << rec.output();
  const auto batch = lines_of(dir + "/batch/short/ground_truth.tum");
  const auto dds = lines_of(dir + "/dds/short/ground_truth.tum");
  ASSERT_EQ(batch.size(), 1601u);  // 8 s at 200 Hz, both ends included
  EXPECT_EQ(dds, batch);
}
