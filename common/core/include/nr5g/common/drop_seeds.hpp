// Monte Carlo drops (docs/evaluation.md, "Monte Carlo evaluation"): the
// `seeds:` and `idealisations:` keys of a scenario, and what one drop seed
// sets. A drop is one run of the scenario with every random stream seeded
// from the drop seed; the trajectory, the cells and every setting stay as
// the scenario states them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "nr5g/common/scenario.hpp"

namespace nr5g {

/// `seeds: {tuning: [..], evaluation: [..]}`. Settings may only be chosen on
/// the tuning seeds; `./nr5g eval` runs the evaluation seeds. Both empty when
/// the scenario declares none; otherwise both non-empty, whole numbers in
/// [0, 2^52], no repeats, and disjoint.
struct SeedDeclaration {
  std::vector<uint64_t> tuning, evaluation;
  bool declared() const { return !evaluation.empty(); }
};

/// Reads and checks `seeds:` of the scenario's root (profile overlay applied).
/// Throws config::ConfigError naming the file and key. load_scenario() calls
/// it, so a malformed declaration stops every run, not only `./nr5g eval`.
SeedDeclaration seed_declaration(const Scenario& scenario);

/// `idealisations:` - what the scenario idealises, one string an item (empty
/// when absent). Throws config::ConfigError on a non-list.
std::vector<std::string> idealisations(const Scenario& scenario);

/// The seeds of every random stream of one drop, derived from the drop seed
/// d: stream k's seed is splitmix64(d + k * 0x9E3779B97F4A7C15) with the top
/// two bits cleared (every seed key accepts [0, 2^62]), for
///   k = 1 robot_sim     the top-level `seed` robot_sim reads (IMU and wheel
///                       odometry noise; the trajectory has no randomness),
///   k = 2 gnb_emulator  `channel.seed` (fading, shadowing, sync, noise),
///   k = 3 ue_receiver   `ue_receiver.seed` (its genetic-algorithm fix),
///   k = 4 rem_mapper    the seed the runner hands rem_mapper (its GA solver;
///                       a plain run hands it the top-level `seed`).
/// A plain run (no drop seed) uses the scenario's values unchanged.
struct DropSeeds {
  uint64_t robot_sim = 0, channel = 0, ue_receiver = 0, rem_mapper = 0;
};
DropSeeds drop_seeds(uint64_t drop_seed);

}  // namespace nr5g
