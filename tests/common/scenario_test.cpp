#include <fstream>

#include <gtest/gtest.h>

#include "nr5g/common/scenario.hpp"

namespace {

std::string write_tmp(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::string& path, const std::string& profile = "default") {
  try {
    nr5g::load_scenario(path, profile);
  } catch (const nr5g::config::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Scenario, EveryShippedScenarioLoadsInBothProfiles) {
  for (const char* name : {"paper_fr1", "paper_fr2", "field_fr1", "field_fr2", "rma_fr1", "rma_fr2", "rma_fr1_pru",
                           "rma_fr2_pru", "smoke"})
    for (const auto& profile : nr5g::profile_names()) {
      const auto s = nr5g::load_scenario(name, profile);
      EXPECT_EQ(s.name, name);
      EXPECT_EQ(s.profile, profile);
    }
}

TEST(Scenario, ProfileOverlayReplacesKeys) {
  const auto path =
      write_tmp("overlay.yaml", "name: o\nimu: {rate_hz: 200}\nprofiles:\n  paper: {imu: {rate_hz: 100}}\n");
  EXPECT_EQ(nr5g::load_scenario(path, "default").root.child("imu").number("rate_hz", 1, 1000), 200.0);
  EXPECT_EQ(nr5g::load_scenario(path, "paper").root.child("imu").number("rate_hz", 1, 1000), 100.0);
}

TEST(Scenario, UnknownSectionIsRejectedByName) {
  const auto path = write_tmp("unknown.yaml", "name: u\nimuu: {rate_hz: 200}\n");
  EXPECT_NE(error_of(path).find("imuu: unknown top-level section"), std::string::npos) << error_of(path);
}

TEST(Scenario, UnknownProfileIsRejected) {
  const auto path = write_tmp("p.yaml", "name: p\n");
  EXPECT_NE(error_of(path, "fast").find("profile 'fast'"), std::string::npos);
  const auto bad = write_tmp("p2.yaml", "name: p\nprofiles: {fast: {}}\n");
  EXPECT_NE(error_of(bad).find("profiles.fast: unknown profile"), std::string::npos) << error_of(bad);
}

TEST(Scenario, MissingNameIsReported) {
  const auto path = write_tmp("noname.yaml", "seed: 3\n");
  EXPECT_NE(error_of(path).find("name: required key is missing"), std::string::npos);
}

// `base:` - a scenario names a file it stands on (relative to itself); its
// keys are merged over the base's, the base's profiles included.
TEST(Scenario, BaseFileIsMergedUnderTheScenario) {
  write_tmp("b_base.yaml",
            "name: from_base\nseed: 7\nimu: {rate_hz: 200, noise: true}\nprofiles:\n  paper: {imu: {rate_hz: 100}}\n");
  const auto path = write_tmp("b_top.yaml", "base: b_base.yaml\nname: top\nimu: {noise: false}\n");
  const auto s = nr5g::load_scenario(path, "default");
  EXPECT_EQ(s.name, "top");
  EXPECT_EQ(s.seed, 7u) << "a key only the base has";
  EXPECT_FALSE(s.root.child("imu").flag("noise")) << "the scenario's key wins";
  EXPECT_EQ(s.root.child("imu").number("rate_hz", 1, 1000), 200.0) << "the rest of the base's map stays";
  EXPECT_EQ(nr5g::load_scenario(path, "paper").root.child("imu").number("rate_hz", 1, 1000), 100.0)
      << "the base's profiles apply";
}

TEST(Scenario, BaseErrorsNameTheFiles) {
  const auto missing = write_tmp("b_missing.yaml", "base: nope.yaml\nname: m\n");
  EXPECT_NE(error_of(missing).find("b_missing.yaml: base: no such file"), std::string::npos) << error_of(missing);
  write_tmp("b_loop_a.yaml", "base: b_loop_b.yaml\nname: a\n");
  const auto loop = write_tmp("b_loop_b.yaml", "base: b_loop_a.yaml\nname: b\n");
  EXPECT_NE(error_of(loop).find("runs in a circle"), std::string::npos) << error_of(loop);
  write_tmp("b_bad_base.yaml", "name: x\nimuu: {rate_hz: 200}\n");
  const auto top = write_tmp("b_bad_top.yaml", "base: b_bad_base.yaml\nname: y\n");
  EXPECT_NE(error_of(top).find("b_bad_top.yaml (over "), std::string::npos) << error_of(top);
  EXPECT_NE(error_of(top).find("b_bad_base.yaml): imuu: unknown top-level section"), std::string::npos)
      << error_of(top);
}

// The two paper scenarios stand on base/paper.yaml and add only the band.
TEST(Scenario, PaperScenariosShareTheirBase) {
  const auto fr1 = nr5g::load_scenario("paper_fr1", "default"), fr2 = nr5g::load_scenario("paper_fr2", "default");
  EXPECT_EQ(fr1.root.child("radio").text("band"), "n78");
  EXPECT_EQ(fr2.root.child("radio").text("band"), "n257");
  EXPECT_EQ(fr1.root.child("channel").integer("seed", 0, 1 << 30), 11);
  EXPECT_EQ(fr2.root.child("channel").integer("seed", 0, 1 << 30), 12);
  EXPECT_EQ(fr1.root.child("channel").child("path_loss").text("model"), "eq13") << "from the base";
  EXPECT_EQ(fr1.root.list("cells").size(), 5u);
  // The base's paper overlay reaches the scenario standing on it.
  const auto paper = nr5g::load_scenario("paper_fr2", "paper").root;
  EXPECT_EQ(paper.child("ue_receiver").child("toa").text("method"), "whole_sample");
  EXPECT_EQ(paper.child("ue_receiver").child("multilateration").text("solver"), "genetic");
  EXPECT_EQ(paper.child("rem_mapper").text("interpolator"), "idw");
}
