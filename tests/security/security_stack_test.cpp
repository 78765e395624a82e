// The whole experiment stack (deploy/stacks/experiment.yaml) through the
// launcher, plain and with DDS-Security (docs/deploy.md, "DDS-Security").
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "process.hpp"

using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string security_dir() { return fs::path(NR5G_SECURITY_TEST_DIR).lexically_normal().string() + "/ours"; }

}  // namespace

namespace {

std::vector<std::string> outputs(const std::string& dir) {
  std::vector<std::string> v;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && (e.path().extension() == ".tum" || e.path().extension() == ".csv"))
      v.push_back(fs::relative(e.path(), dir).string());
  std::sort(v.begin(), v.end());
  return v;
}

// The whole experiment stack (8 processes, lockstep) with --set
// security=DIR: every process authenticates with its own identity and gets
// every topic it needs from its grant, and the outputs are byte-identical to
// the plain stack's. ~25 s: label `slow`.
TEST(SecurityStack, SecureExperimentEqualsPlain) {
  const std::string base =
      fs::path(testing::TempDir() + "/nr5g_secure_exp_" + std::to_string(getpid())).lexically_normal().string();
  fs::remove_all(base);
  const std::string stack = std::string(NR5G_SOURCE_DIR) + "/deploy/stacks/experiment.yaml";
  const auto [pc, pout] = nr5g::test::run({nr5g::test::bin("nr5g_launch"), stack, "--set", "scenario=smoke", "--set",
                                           "out=" + base + "/plain", "--set", "domain=209"},
                                          {}, 240s);
  ASSERT_EQ(pc, 0) << pout;
  const auto [sc, sout] =
      nr5g::test::run({nr5g::test::bin("nr5g_launch"), stack, "--set", "scenario=smoke", "--set",
                       "out=" + base + "/secure", "--set", "domain=209", "--set", "security=" + security_dir()},
                      {}, 240s);
  ASSERT_EQ(sc, 0) << sout;
  for (const char* p :
       {"robot_sim", "gnb_emulator", "pru", "ue_receiver", "pose_fusion", "factor_graph", "rem_mapper", "evaluator"})
    EXPECT_NE(sout.find(std::string("DDS-Security on: identity '") + p + "'"), std::string::npos) << p;
  const auto files = outputs(base + "/plain");
  ASSERT_GE(files.size(), 10u);
  EXPECT_EQ(outputs(base + "/secure"), files);
  for (const auto& f : files) EXPECT_EQ(slurp(base + "/secure/" + f), slurp(base + "/plain/" + f)) << f;
  fs::remove_all(base);
}

}  // namespace
