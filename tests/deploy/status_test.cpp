// nr5g_status (./nr5g status): the table names every process that publishes
// nr5g/status and its topics, and flags what needs attention.
#include <gtest/gtest.h>

#include "process.hpp"

namespace {

const std::map<std::string, std::string> kEnv{{"NR5G_DOMAIN", "145"}};

}  // namespace

// robot_sim alone: its writers have no readers, which the table must say.
TEST(StatusTool, ShowsProcessesTopicsAndUnmatchedWriters) {
  nr5g::test::Process sim({nr5g::test::bin("robot_sim"), "--scenario", "smoke", "--rate", "1"}, kEnv);
  const auto [code, out] =
      nr5g::test::run({nr5g::test::bin("nr5g_status"), "--duration", "3"}, kEnv, std::chrono::seconds(30));
  EXPECT_EQ(code, 0) << out << "\n--- robot_sim:\n" << sim.output();
  EXPECT_NE(out.find("1 process(es)"), std::string::npos) << out;
  EXPECT_NE(out.find("robot_sim"), std::string::npos) << out;
  EXPECT_NE(out.find("running"), std::string::npos) << out;
  for (const char* topic : {"nr5g/imu", "nr5g/ground_truth", "nr5g/wheel_odom"})
    EXPECT_NE(out.find(topic), std::string::npos) << topic << "\n" << out;
  EXPECT_NE(out.find("NO READER"), std::string::npos) << out;
  EXPECT_NE(out.find("nobody subscribes"), std::string::npos) << out;
  EXPECT_EQ(out.find("\033["), std::string::npos) << "no colours when not on a terminal";
}

// A reader whose writer is absent (evaluator with nothing upstream) is flagged.
TEST(StatusTool, FlagsTopicsNobodyPublishes) {
  const std::map<std::string, std::string> env{{"NR5G_DOMAIN", "146"}};
  const std::string out_dir = testing::TempDir() + "/status_eval";
  nr5g::test::Process eval({nr5g::test::bin("evaluator"), "--scenario", "smoke", "--out", out_dir}, env);
  const auto [code, out] =
      nr5g::test::run({nr5g::test::bin("nr5g_status"), "--duration", "3"}, env, std::chrono::seconds(30));
  EXPECT_EQ(code, 0) << out << "\n--- evaluator:\n" << eval.output();
  EXPECT_NE(out.find("evaluator"), std::string::npos) << out;
  EXPECT_NE(out.find("NO WRITER"), std::string::npos) << out;
  EXPECT_NE(out.find("no process here publishes it"), std::string::npos) << out;
}

TEST(StatusTool, SaysSoWhenNobodyAnswers) {
  const auto [code, out] = nr5g::test::run({nr5g::test::bin("nr5g_status"), "--duration", "1.5"},
                                           {{"NR5G_DOMAIN", "147"}}, std::chrono::seconds(30));
  EXPECT_EQ(code, 1) << out;
  EXPECT_NE(out.find("no process answered"), std::string::npos) << out;
}
