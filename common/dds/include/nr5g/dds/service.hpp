// The shell every DDS process shares: command line (CLI11), logging,
// scenario loading, shutdown handling and error reporting. A bad
// configuration stops the process with a message naming the key (exit 2);
// nothing else about the process is special.
#pragma once

#include <functional>
#include <string>

#include <CLI/CLI.hpp>

#include "nr5g/common/scenario.hpp"
#include "nr5g/dds/participant.hpp"

namespace nr5g::dds {

struct ServiceArgs {
  std::string scenario = "paper_fr1";  // name under config/scenarios/ or a path
  std::string profile = "default";
  std::string log_level = "info";
  Options dds;
  std::vector<std::string> waits;  // --wait TOPIC:N
  double wait_timeout_s = 60.0;
};

class Service {
 public:
  explicit Service(std::string name, std::string description);
  CLI::App& cli() { return app_; }
  const ServiceArgs& args() const { return args_; }
  const std::string& name() const { return name_; }

  /// Parses the command line, sets up logging and signal handlers, loads the
  /// scenario and calls body(scenario). Returns the process exit code:
  /// body's, 2 for configuration errors, 3 for DDS errors, 1 otherwise.
  int run(int argc, char** argv, const std::function<int(const Scenario&)>& body);

  /// Blocks until, for every `--wait TOPIC:N`, this process's writer of TOPIC
  /// has N matched readers: a process creates its writers, waits, and only
  /// then subscribes to its inputs, so nothing upstream starts publishing
  /// into the void. Returns false (logged) on timeout or shutdown; throws
  /// config::ConfigError for a malformed spec or a topic it does not write.
  bool wait_for_readers(const Participant& participant) const;

  /// Polls `done()` under the participant's callback lock (every 10 ms)
  /// until it holds, shutdown is requested or --wait-timeout passes;
  /// returns its last value (e.g. every announced cell learnt).
  bool wait_until(Participant& participant, const std::function<bool()>& done) const;

 private:
  std::string name_;
  CLI::App app_;
  ServiceArgs args_;
};

}  // namespace nr5g::dds
