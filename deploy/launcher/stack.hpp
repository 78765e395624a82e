// Stack files (deploy/stacks/*.yaml): which processes to start, with which
// arguments and environment, and what ends the stack. docs/deploy.md.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace nr5g::launch {

struct ProcessSpec {
  std::string name;
  std::vector<std::string> command;         // argv; command[0] resolved in ${bin} first
  std::map<std::string, std::string> env;   // added to the launcher's environment
  bool ends_stack = false;                  // its clean exit ends the scenario
  std::string restart = "never";            // never | on-failure
  int max_restarts = 3;
  double start_delay_s = 0.0;
  std::string netns;                        // run inside `ip netns exec NETNS`
};

struct StackSpec {
  std::string name;
  std::string description;
  std::map<std::string, std::string> vars;
  std::map<std::string, std::string> env;
  std::vector<ProcessSpec> processes;
  double stop_timeout_s = 10.0;  // per process, SIGINT then SIGKILL
};

/// Loads a stack file, substituting ${var} from `overrides`, the file's
/// `vars:` and the built-ins ${source} and ${bin}. Throws config::ConfigError
/// naming the key on errors, including an unknown ${var}.
StackSpec load_stack(const std::string& path, const std::map<std::string, std::string>& overrides,
                     const std::string& source_dir, const std::string& bin_dir);

/// Replaces every ${name} in `text`; throws std::out_of_range naming it.
std::string substitute(const std::string& text, const std::map<std::string, std::string>& vars);

}  // namespace nr5g::launch
