#include "nr5g/common/scenario.hpp"

#include <algorithm>
#include <filesystem>

namespace nr5g {
namespace {

// Top-level sections and who owns them (docs/configuration.md).
const std::vector<std::string>& known_sections() {
  static const std::vector<std::string> s{
      "name", "description", "seed", "robot_id", "duration_s", "profiles", "ue",
      // robot_sim
      "world", "trajectory", "imu", "wheel_odom", "ground_truth", "replay",
      // gnb_emulator / ue_receiver (radio)
      "cells", "radio", "channel", "ue_receiver",
      // estimation and mapping
      "pose_fusion", "factor_graph", "rem_mapper",
      // evaluation
      "evaluation"};
  return s;
}

}  // namespace

std::string scenario_path(const std::string& name_or_path) {
  if (name_or_path.find('/') != std::string::npos || (name_or_path.size() > 5 &&
      name_or_path.compare(name_or_path.size() - 5, 5, ".yaml") == 0))
    return name_or_path;
  return std::string(NR5G_SOURCE_DIR) + "/config/scenarios/" + name_or_path + ".yaml";
}

Scenario load_scenario(const std::string& file, const std::string& profile) {
  const auto& profiles = profile_names();
  if (std::find(profiles.begin(), profiles.end(), profile) == profiles.end())
    throw config::ConfigError("profile '" + profile + "' is not one of {default, paper}");
  const std::string path = scenario_path(file);
  config::Node base = config::Node::load_file(path);
  config::Node root = base;
  if (base.has("profiles")) {
    config::Node all = base.child("profiles");
    for (const auto& k : all.keys())
      if (std::find(profiles.begin(), profiles.end(), k) == profiles.end())
        throw config::ConfigError(all.where(k) + ": unknown profile (allowed: default, paper)");
    if (all.has(profile)) root = base.merged_with(all.child(profile));
  }
  for (const auto& k : root.keys())
    if (std::find(known_sections().begin(), known_sections().end(), k) == known_sections().end())
      throw config::ConfigError(root.where(k) + ": unknown top-level section (misspelt? see "
                                "docs/configuration.md)");
  Scenario s{root.text("name"), profile,
             static_cast<uint32_t>(root.integer("robot_id", 0, 1'000'000, 1)),
             static_cast<uint64_t>(root.integer("seed", 0, INT64_MAX, 1)),
             root.number("duration_s", 0.0, 1e6, 0.0, "s"), Eigen::Vector3d(0.0, 0.0, 1.0), root};
  const config::Node ue = root.child_or_empty("ue");
  if (ue.has("lever_arm_m")) {
    const auto v = ue.numbers("lever_arm_m", 3, -10.0, 10.0, "m");
    s.p_AinB = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  ue.check_unknown();
  return s;
}

}  // namespace nr5g
