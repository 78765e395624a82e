// The reference of every scenario key, generated from the parsers
// themselves (docs/configuration-keys.md; nr5g_config_keys writes it).
#pragma once

#include <string>

namespace nr5g::pipeline {

/// Parses every scenario file of `dir` (but robot_sim_defaults.yaml) in
/// every profile with key recording on, and returns the Markdown table of
/// every key a parser read: type, allowed values, unit, default. Throws
/// config::ConfigError when a scenario does not parse.
std::string key_reference(const std::string& dir);

}  // namespace nr5g::pipeline
