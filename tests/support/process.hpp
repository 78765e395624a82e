// Test support: start a program with arguments and environment, capture its
// combined output, wait with a timeout. Used by the multi-process tests.
#pragma once

#include <chrono>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <sys/types.h>

namespace nr5g::test {

class Process {
 public:
  Process(std::vector<std::string> argv, std::map<std::string, std::string> env = {});
  ~Process();  // kills the process group if still running
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  pid_t pid() const { return pid_; }
  bool running();
  /// Waits up to `timeout`; returns the exit code (128 + signal), or -1 on timeout.
  int wait(std::chrono::milliseconds timeout);
  void signal(int sig);
  /// Everything the process wrote to stdout and stderr so far.
  const std::string& output();

 private:
  void drain(int timeout_ms);
  pid_t pid_ = -1;
  int fd_ = -1;
  bool exited_ = false;
  int code_ = -1;
  std::string out_;
};

/// Runs to completion (or timeout, then kills it); returns {exit code, output}.
std::pair<int, std::string> run(std::vector<std::string> argv, std::map<std::string, std::string> env = {},
                                std::chrono::milliseconds timeout = std::chrono::seconds(60));

/// Local addresses ("a.b.c.d" or IPv6 hex) of every inet socket `pid` owns,
/// read from /proc/PID/net (its own network namespace, e.g. `ip netns exec`).
std::vector<std::string> socket_addresses(pid_t pid);

/// Polls `pred` every 20 ms until it holds or `timeout` passes; its last value.
template <class Pred>
bool eventually(Pred pred, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return pred();
}

/// Path of a built executable (tests get NR5G_BIN_DIR from CMake).
std::string bin(const std::string& name);

}  // namespace nr5g::test
