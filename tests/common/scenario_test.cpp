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
  for (const char* name : {"paper_fr1", "paper_fr2", "field_fr1", "field_fr2", "smoke"})
    for (const auto& profile : nr5g::profile_names()) {
      const auto s = nr5g::load_scenario(name, profile);
      EXPECT_EQ(s.name, name);
      EXPECT_EQ(s.profile, profile);
    }
}

TEST(Scenario, ProfileOverlayReplacesKeys) {
  const auto path = write_tmp("overlay.yaml", "name: o\nimu: {rate_hz: 200}\nprofiles:\n  paper: {imu: {rate_hz: 100}}\n");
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
