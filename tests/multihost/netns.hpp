// Two network namespaces joined by a veth pair: two "hosts" for multi-host
// DDS tests. Created by the test, removed by the destructor (also when an
// assertion fails: gtest unwinds the test body). Names carry the test's tag
// and pid so parallel ctest runs cannot collide; the veth ends are created
// directly inside the namespaces, so nothing ever appears on the host's
// interfaces. Multicast is off on every interface of both namespaces.
#pragma once

#include <string>
#include <vector>

#include <sys/types.h>

namespace nr5g::test {

class NetnsPair {
 public:
  /// subnet: the third octet of 10.77.<subnet>.0/24; robot .1, mec .2.
  NetnsPair(const std::string& tag, int subnet);
  ~NetnsPair();
  NetnsPair(const NetnsPair&) = delete;
  NetnsPair& operator=(const NetnsPair&) = delete;

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  const std::string& robot() const { return robot_; }
  const std::string& mec() const { return mec_; }
  const std::string& robot_ip() const { return robot_ip_; }
  const std::string& mec_ip() const { return mec_ip_; }
  /// argv prefix that runs a command inside a namespace.
  static std::vector<std::string> exec_in(const std::string& ns);
  /// Pids of the processes inside a namespace (`ip netns pids`).
  static std::vector<pid_t> pids(const std::string& ns);

 private:
  bool sh(const std::vector<std::string>& argv);
  std::string robot_, mec_, robot_ip_, mec_ip_;
  std::string error_;
};

/// One network namespace with only the loopback interface (multicast off):
/// whatever binds 0.0.0.0 inside can reach nothing but loopback.
class LoopbackNetns {
 public:
  explicit LoopbackNetns(const std::string& tag);
  ~LoopbackNetns();
  LoopbackNetns(const LoopbackNetns&) = delete;
  LoopbackNetns& operator=(const LoopbackNetns&) = delete;
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  const std::string& name() const { return name_; }

 private:
  std::string name_, error_;
};


/// True when the process can create network namespaces (root, iproute2).
bool can_create_netns();

}  // namespace nr5g::test
