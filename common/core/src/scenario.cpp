#include "nr5g/common/scenario.hpp"

#include <algorithm>
#include <filesystem>

namespace nr5g {
namespace {

// Top-level sections and who owns them (docs/configuration.md).
const std::vector<std::string>& known_sections() {
  static const std::vector<std::string> s{"base", "name", "description", "seed", "robot_id", "duration_s", "profiles",
                                          "ue",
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

/// The file with its `base:` chain applied: each file's keys over its
/// base's (a path relative to the file), at most four deep, no cycles.
config::Node load_layered(const std::string& path, std::vector<std::string>& chain) {
  namespace fs = std::filesystem;
  const std::string canonical = fs::weakly_canonical(path).string();
  if (std::find(chain.begin(), chain.end(), canonical) != chain.end())
    throw config::ConfigError(path + ": `base:` chain runs in a circle (" + chain.front() + " ...)");
  if (chain.size() >= 4) throw config::ConfigError(path + ": `base:` chain deeper than 4 files");
  chain.push_back(canonical);
  config::Node file = config::Node::load_file(path);
  const std::string rel = file.text("base", "");  // optional: a file this one stands on
  if (rel.empty()) return file;
  const std::string base_path = (fs::path(path).parent_path() / rel).string();
  if (!fs::exists(base_path)) throw config::ConfigError(file.where("base") + ": no such file " + base_path);
  return file.layered_over(load_layered(base_path, chain));
}

}  // namespace

std::string scenario_path(const std::string& name_or_path) {
  if (name_or_path.find('/') != std::string::npos ||
      (name_or_path.size() > 5 && name_or_path.compare(name_or_path.size() - 5, 5, ".yaml") == 0))
    return name_or_path;
  return std::string(NR5G_SOURCE_DIR) + "/config/scenarios/" + name_or_path + ".yaml";
}

Scenario load_scenario(const std::string& file, const std::string& profile) {
  const auto& profiles = profile_names();
  if (std::find(profiles.begin(), profiles.end(), profile) == profiles.end())
    throw config::ConfigError("profile '" + profile + "' is not one of {default, paper}");
  const std::string path = scenario_path(file);
  std::vector<std::string> chain;
  config::Node base = load_layered(path, chain);
  base.ignore("base");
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
      throw config::ConfigError(root.where(k) +
                                ": unknown top-level section (misspelt? see "
                                "docs/configuration.md)");
  Scenario s;  // absent keys keep the members' initialisers (scenario.hpp)
  s.name = root.text("name");
  s.profile = profile;
  s.robot_id = static_cast<uint32_t>(root.integer("robot_id", 0, 1'000'000, s.robot_id));
  s.seed = static_cast<uint64_t>(root.integer("seed", 0, INT64_MAX, static_cast<int64_t>(s.seed)));
  s.duration_s = root.number("duration_s", 0.0, 1e6, s.duration_s, "s");
  s.root = root;
  const config::Node ue = root.child_or_empty("ue");
  if (ue.has("lever_arm_m")) {
    const auto v = ue.numbers("lever_arm_m", 3, -10.0, 10.0, "m");
    s.p_AinB = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  ue.check_unknown();
  return s;
}

}  // namespace nr5g
