// Stack files (deploy/stacks/*.yaml): which processes to start, with which
// arguments and environment, and what ends the stack. docs/deploy.md.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace nr5g::launch {

struct ProcessSpec {
  std::string name;
  std::vector<std::string> command;        // argv; command[0] resolved in ${bin} first
  std::map<std::string, std::string> env;  // added to the launcher's environment
  bool ends_stack = false;                 // its clean exit ends the scenario
  std::string restart = "never";           // never | on-failure
  int max_restarts = 3;
  double start_delay_s = 0.0;
  std::string netns;             // run inside `ip netns exec NETNS`
  bool stop_last = false;        // stopped after every other process (discovery server)
  double stop_timeout_s = -1.0;  // SIGINT then SIGKILL after this; < 0: the stack's
};

/// A file the launcher renders before starting anything: `template` with
/// every ${var} replaced (the stack's vars, ${source}, ${bin}, ${run_dir}),
/// written to `output`. How multi-host DDS profiles get their addresses:
/// Fast DDS 2.9 XML cannot read environment variables.
struct FileSpec {
  std::string template_path;
  std::string output;
};

/// A Fast DDS Discovery Server (`fastdds discovery`) the stack runs: started
/// before the first process, stopped after the last one.
struct DiscoveryServerSpec {
  bool enabled = false;
  int id = 0;                                     // server id: its GUID prefix is 44.53.<id>.5f.45.50.52.4f.53.49.4d.41
  std::string address;                            // IPv4 address it listens on (without xml)
  int port = 11811;                               // UDP port it listens on (without xml)
  std::string xml;                                // Fast DDS profile file with the server's participant profile
  std::string profile = "nr5g_discovery_server";  // its name in xml
  std::string netns;
};

struct StackSpec {
  std::string name;
  std::string description;
  std::map<std::string, std::string> vars;
  std::map<std::string, std::string> env;
  std::vector<FileSpec> files;
  DiscoveryServerSpec discovery_server;
  std::vector<ProcessSpec> processes;  // without the discovery server
  double stop_timeout_s = 10.0;        // per process, SIGINT then SIGKILL
};

/// Loads a stack file, substituting ${var} from `overrides`, the file's
/// `vars:` and the built-ins ${source}, ${bin} and ${run_dir}. Throws
/// config::ConfigError naming the key on errors, including an unknown ${var}.
StackSpec load_stack(const std::string& path, const std::map<std::string, std::string>& overrides,
                     const std::string& source_dir, const std::string& bin_dir,
                     const std::string& run_dir = "/tmp/nr5g-run");

/// Renders every `files:` entry (creating the output's directory). Throws
/// config::ConfigError naming the template and the variable on errors.
void render_files(const StackSpec& stack);

/// The process that runs the stack's discovery server: `fastdds discovery
/// -x PROFILE@XML` when xml is set (the server's transport whitelisted like
/// the clients'), else `fastdds discovery -i ID -l ADDRESS -p PORT` (builtin
/// transports: binds every interface). stop_last is set.
ProcessSpec discovery_server_process(const DiscoveryServerSpec& ds);

/// Replaces every ${name} in `text`; throws std::out_of_range naming it.
std::string substitute(const std::string& text, const std::map<std::string, std::string>& vars);

}  // namespace nr5g::launch
