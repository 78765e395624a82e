// Scenario files (config/scenarios/*.yaml) describe a run end to end. Each
// process reads the sections it owns; this loader applies the profile
// overlay and rejects unknown top-level sections.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "nr5g/common/config.hpp"

namespace nr5g {

/// The processing profiles: the paper-faithful pipeline and our best.
inline const std::vector<std::string>& profile_names() {
  static const std::vector<std::string> names{"default", "paper"};
  return names;
}

struct Scenario {
  std::string name;     // `name:` key, e.g. paper_fr1
  std::string profile;  // default | paper
  uint32_t robot_id = 1;
  uint64_t seed = 1;
  /// `duration_s:` - cut the scenario after this much time (0: the whole
  /// trajectory). Used by short scenarios such as smoke.
  double duration_s = 0.0;
  /// `ue.lever_arm_m`: the UE antenna in the base frame (default 1 m above B,
  /// paper sec. 4).
  Eigen::Vector3d p_AinB{0.0, 0.0, 1.0};
  config::Node root;  // profile overlay applied (default: an empty map)
};

/// Loads `file`, checks `profile`, merges `profiles.<profile>` over the root
/// and validates the top-level section names. Throws config::ConfigError.
Scenario load_scenario(const std::string& file, const std::string& profile);

/// Resolves a scenario given by name (config/scenarios/<name>.yaml of the
/// source tree) or by path.
std::string scenario_path(const std::string& name_or_path);

}  // namespace nr5g
