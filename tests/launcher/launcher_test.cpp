// The launcher: stack files, and its process management with real processes.
#include <csignal>
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>

#include "nr5g/common/config.hpp"
#include "process.hpp"
#include "stack.hpp"

namespace {

std::string write_stack(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string load_error(const std::string& path, std::map<std::string, std::string> overrides = {}) {
  try {
    nr5g::launch::load_stack(path, overrides, "/src", "/bin");
  } catch (const nr5g::config::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(StackFile, SubstitutesVariablesAndOverrides) {
  const auto path = write_stack("ok.yaml",
                                "name: t\nvars: {rate: '1', out: x}\nprocesses:\n"
                                "  - {name: a, command: ['${bin}/a', --rate, '${rate}', '${out}/${source}']}\n");
  const auto s = nr5g::launch::load_stack(path, {{"rate", "20"}}, "/src", "/bin");
  ASSERT_EQ(s.processes.size(), 1u);
  EXPECT_EQ(s.processes[0].command, (std::vector<std::string>{"/bin/a", "--rate", "20", "x//src"}));
}

TEST(StackFile, VariablesMayUseSourceAndBin) {
  const auto path = write_stack("vv.yaml",
                                "name: t\nvars: {cfg: '${source}/x.xml'}\nprocesses:\n"
                                "  - {name: a, command: [a, '${cfg}']}\n");
  EXPECT_EQ(nr5g::launch::load_stack(path, {}, "/src", "/bin").processes[0].command[1], "/src/x.xml");
  EXPECT_EQ(nr5g::launch::load_stack(path, {{"cfg", "/other.xml"}}, "/src", "/bin").processes[0].command[1],
            "/other.xml");
}

TEST(StackFile, UnknownVariableIsNamed) {
  const auto path = write_stack("badvar.yaml", "name: t\nprocesses:\n  - {name: a, command: [a, '${rat}']}\n");
  EXPECT_NE(load_error(path).find("${rat}"), std::string::npos) << load_error(path);
}

TEST(StackFile, OverrideOfUndeclaredVariableIsRejected) {
  const auto path = write_stack("o.yaml", "name: t\nvars: {rate: '1'}\nprocesses:\n  - {name: a, command: [a]}\n");
  const auto msg = load_error(path, {{"speed", "3"}});
  EXPECT_NE(msg.find("no variable 'speed'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("rate"), std::string::npos) << msg;
}

TEST(StackFile, DuplicateNamesAndUnknownKeysAreRejected) {
  EXPECT_NE(load_error(write_stack("dup.yaml",
                                   "name: t\nprocesses:\n  - {name: a, command: [a]}\n"
                                   "  - {name: a, command: [b]}\n"))
                .find("appears twice"),
            std::string::npos);
  EXPECT_NE(load_error(write_stack("unk.yaml", "name: t\nprocesses:\n  - {name: a, command: [a], restrat: x}\n"))
                .find("processes[0].restrat"),
            std::string::npos);
}

TEST(StackFile, ShippedStacksLoad) {
  for (const auto& e : std::filesystem::directory_iterator(std::string(NR5G_SOURCE_DIR) + "/deploy/stacks")) {
    if (e.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(nr5g::launch::load_stack(e.path().string(), {}, NR5G_SOURCE_DIR, NR5G_BIN_DIR)) << e.path();
  }
}

TEST(Launcher, ExitsNonZeroWhenAProcessDiesAndStopsTheOthers) {
  const auto path = write_stack("dies.yaml",
                                "name: dies\nprocesses:\n"
                                "  - {name: sleeper, command: [sleep, '60']}\n"
                                "  - {name: crasher, command: [sh, -c, 'sleep 0.5; echo boom; exit 3']}\n");
  const auto t0 = std::chrono::steady_clock::now();
  const auto [code, out] = nr5g::test::run({nr5g::test::bin("nr5g_launch"), path}, {}, std::chrono::seconds(30));
  EXPECT_EQ(code, 1) << out;
  EXPECT_NE(out.find("crasher] boom"), std::string::npos) << out;
  EXPECT_NE(out.find("crasher died unexpectedly (exit code 3)"), std::string::npos) << out;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(20)) << "the sleeper was not stopped";
}

TEST(Launcher, InterruptStopsEveryProcess) {
  const auto path = write_stack("int.yaml",
                                "name: int\nprocesses:\n"
                                "  - {name: a, command: [sleep, '60']}\n"
                                "  - {name: b, command: [sh, -c, 'trap \"echo b-stopping; exit 0\" INT; "
                                "while true; do sleep 0.1; done']}\n");
  nr5g::test::Process p({nr5g::test::bin("nr5g_launch"), path});
  std::this_thread::sleep_for(std::chrono::seconds(1));
  kill(p.pid(), SIGINT);
  const int code = p.wait(std::chrono::seconds(30));
  EXPECT_EQ(code, 130) << p.output();
  EXPECT_NE(p.output().find("b-stopping"), std::string::npos) << p.output();
}

TEST(Launcher, RestartsOnFailureUpToTheLimit) {
  const auto path = write_stack("restart.yaml",
                                "name: r\nprocesses:\n"
                                "  - {name: flaky, command: [sh, -c, 'echo try; exit 5'], restart: on-failure,"
                                " max_restarts: 2}\n");
  const auto [code, out] = nr5g::test::run({nr5g::test::bin("nr5g_launch"), path}, {}, std::chrono::seconds(30));
  EXPECT_EQ(code, 1) << out;
  std::size_t tries = 0;
  for (std::size_t pos = 0; (pos = out.find("flaky] try", pos)) != std::string::npos; ++pos) ++tries;
  EXPECT_EQ(tries, 3u) << out;
}

// robot_sim and the recorder over DDS: the scenario's end stops the stack and
// the ground truth covers the whole smoke scenario at 200 Hz.
TEST(Launcher, ScenarioEndStopsStackAndGroundTruthIsComplete) {
  const std::string out_dir = testing::TempDir() + "/launch_run";
  std::filesystem::remove_all(out_dir);
  const auto [code, out] =
      nr5g::test::run({nr5g::test::bin("nr5g_launch"), std::string(NR5G_SOURCE_DIR) + "/deploy/stacks/sim.yaml",
                       "--set", "scenario=smoke", "--set", "rate=20", "--set", "out=" + out_dir, "--set", "domain=111"},
                      {}, std::chrono::seconds(90));
  ASSERT_EQ(code, 0) << out;
  std::ifstream in(out_dir + "/smoke/ground_truth.tum");
  ASSERT_TRUE(in.good()) << out;
  std::size_t lines = 0;
  std::string line, first, last;
  while (std::getline(in, line)) {
    if (lines++ == 0) first = line;
    last = line;
  }
  // smoke: 60 s at 200 Hz, stamps 0 .. 60 s inclusive
  EXPECT_EQ(lines, 12001u) << out;
  EXPECT_EQ(first.rfind("0.000000000 0.000000 0.000000 ", 0), 0u) << first;
  EXPECT_EQ(last.rfind("60.000000000 ", 0), 0u) << last;
}
