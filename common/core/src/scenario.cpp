#include "nr5g/common/scenario.hpp"

#include "nr5g/common/drop_seeds.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace nr5g {
namespace {

// Top-level sections and who owns them (docs/configuration.md).
const std::vector<std::string>& known_sections() {
  static const std::vector<std::string> s{"base", "name", "description", "seed", "robot_id", "duration_s", "profiles",
                                          "ue", "seeds", "idealisations",
                                          // robot_sim
                                          "world", "trajectory", "imu", "wheel_odom", "ground_truth", "replay",
                                          // gnb_emulator / ue_receiver (radio)
                                          "cells", "radio", "channel", "ue_receiver",
                                          // estimation and mapping
                                          "pose_fusion", "factor_graph", "rem_mapper",
                                          // the positioning reference unit (its process; its truth: channel.pru)
                                          "pru",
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

/// One list of `seeds:`: whole numbers in [0, 2^52] (exact as YAML doubles),
/// no repeats, non-empty.
std::vector<uint64_t> seed_list(const config::Node& seeds, const std::string& key) {
  const auto v = seeds.numbers(key, 0, 0.0, static_cast<double>(int64_t{1} << 52));
  std::vector<uint64_t> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i] != std::floor(v[i]))
      throw config::ConfigError(seeds.where(key) + "[" + std::to_string(i) + "] must be a whole number");
    const auto s = static_cast<uint64_t>(v[i]);
    if (std::find(out.begin(), out.end(), s) != out.end())
      throw config::ConfigError(seeds.where(key) + ": seed " + std::to_string(s) + " is listed twice");
    out.push_back(s);
  }
  return out;
}

uint64_t splitmix64(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

DropSeeds drop_seeds(uint64_t d) {
  auto stream = [d](uint64_t k) { return splitmix64(d + 0x9E3779B97F4A7C15ull * k) & ((uint64_t{1} << 62) - 1); };
  return {stream(1), stream(2), stream(3), stream(4)};
}

SeedDeclaration seed_declaration(const Scenario& scenario) {
  SeedDeclaration d;
  if (!scenario.root.has("seeds")) return d;
  // Tuning and evaluation must not share a drop: settings chosen on a seed
  // would be scored on it.
  const config::Node seeds = scenario.root.child("seeds");
  d.tuning = seed_list(seeds, "tuning");
  d.evaluation = seed_list(seeds, "evaluation");
  for (const uint64_t t : d.tuning)
    if (std::find(d.evaluation.begin(), d.evaluation.end(), t) != d.evaluation.end())
      throw config::ConfigError(seeds.where("evaluation") + ": seed " + std::to_string(t) +
                                " is also in seeds.tuning (the tuning and evaluation seeds must be disjoint)");
  seeds.check_unknown();
  return d;
}

std::vector<std::string> idealisations(const Scenario& scenario) {
  if (!scenario.root.has("idealisations")) return {};
  return scenario.root.texts("idealisations");
}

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
  seed_declaration(s);  // checks `seeds:` (drop_seeds.hpp)
  idealisations(s);
  return s;
}

}  // namespace nr5g
