#include "netns.hpp"

#include <unistd.h>

#include <csignal>
#include <sstream>
#include <tuple>

#include "process.hpp"

namespace nr5g::test {

namespace {

/// Runs `argv`; on failure records the command and its output in `error`.
bool sh_or_explain(const std::vector<std::string>& argv, std::string& error) {
  const auto [code, out] = run(argv, {}, std::chrono::seconds(10));
  if (code == 0) return true;
  std::string cmd;
  for (const auto& a : argv) cmd += (cmd.empty() ? "" : " ") + a;
  error = cmd + " failed (" + std::to_string(code) + "): " + out;
  return false;
}

/// Waits until `dev` in `ns` reports state UP (Fast DDS drops a whitelisted
/// interface that is not running when the participant starts).
bool wait_up(const std::string& ns, const std::string& dev, std::string& error) {
  const bool up = eventually(
      [&] {
        const auto [code, out] = run({"ip", "-n", ns, "-o", "link", "show", "dev", dev}, {}, std::chrono::seconds(5));
        return code == 0 && out.find("state UP") != std::string::npos;
      },
      std::chrono::seconds(10));
  if (!up) error = dev + " in " + ns + " did not come up within 10 s";
  return up;
}

}  // namespace

NetnsPair::NetnsPair(const std::string& tag, int subnet) {
  const std::string suffix = tag + std::to_string(getpid());
  robot_ = "nr5g_r_" + suffix;
  mec_ = "nr5g_m_" + suffix;
  robot_ip_ = "10.77." + std::to_string(subnet) + ".1";
  mec_ip_ = "10.77." + std::to_string(subnet) + ".2";
  // A namespace of the same name can only be a leftover of a killed run with
  // the same pid: remove it first.
  run({"ip", "netns", "del", robot_}, {}, std::chrono::seconds(10));
  run({"ip", "netns", "del", mec_}, {}, std::chrono::seconds(10));
  if (!sh({"ip", "netns", "add", robot_}) || !sh({"ip", "netns", "add", mec_})) return;
  // Both veth ends are born inside their namespaces (never on the host).
  if (!sh({"ip", "link", "add", "veth_r", "netns", robot_, "type", "veth", "peer", "name", "veth_m", "netns", mec_}))
    return;
  for (const auto& [ns, dev, ip] : {std::tuple{robot_, "veth_r", robot_ip_}, std::tuple{mec_, "veth_m", mec_ip_}}) {
    if (!sh({"ip", "-n", ns, "link", "set", "lo", "multicast", "off"}) ||
        !sh({"ip", "-n", ns, "link", "set", "lo", "up"}) ||
        !sh({"ip", "-n", ns, "link", "set", dev, "multicast", "off"}) ||
        !sh({"ip", "-n", ns, "addr", "add", ip + "/24", "dev", dev}) || !sh({"ip", "-n", ns, "link", "set", dev, "up"}))
      return;
  }
  // Fast DDS enumerates interfaces once, when a participant is created, and
  // silently drops a whitelisted one that is not running yet ("All whitelist
  // interfaces were filtered out"): wait until both ends report state UP.
  for (const auto& [ns, dev] : {std::pair{robot_, "veth_r"}, std::pair{mec_, "veth_m"}}) {
    const bool up = eventually(
        [&, ns = ns, dev = dev] {
          const auto [code, out] = run({"ip", "-n", ns, "-o", "link", "show", "dev", dev}, {}, std::chrono::seconds(5));
          return code == 0 && out.find("state UP") != std::string::npos;
        },
        std::chrono::seconds(10));
    if (!up) {
      error_ = std::string(dev) + " in " + ns + " did not come up within 10 s";
      return;
    }
  }
}

NetnsPair::~NetnsPair() {
  // Processes still inside would keep the namespace alive: kill them first.
  for (const auto& ns : {robot_, mec_}) {
    for (pid_t p : pids(ns)) kill(p, SIGKILL);
    run({"ip", "netns", "del", ns}, {}, std::chrono::seconds(10));
  }
}

NetnsLink::NetnsLink(const std::string& tag, int subnet) {
  const std::string suffix = tag + std::to_string(getpid());
  robot_ = "nr5g_r_" + suffix;
  link_ = "nr5g_k_" + suffix;
  mec_ = "nr5g_m_" + suffix;
  robot_ip_ = "10.77." + std::to_string(subnet) + ".1";
  mec_ip_ = "10.77." + std::to_string(subnet) + ".2";
  for (const auto& ns : {robot_, link_, mec_})
    run({"ip", "netns", "del", ns}, {}, std::chrono::seconds(10));  // leftovers
  for (const auto& ns : {robot_, link_, mec_})
    if (!sh_or_explain({"ip", "netns", "add", ns}, error_)) return;
  // No IPv6 in the link namespace, set before its veths exist so they never
  // get a link-local address, never send a router solicitation or MLD report:
  // the bridge's ends stay silent. (A kernel without IPv6 has nothing to
  // switch off.)
  if (access("/proc/sys/net/ipv6", F_OK) == 0) {
    for (const char* key : {"net.ipv6.conf.all.disable_ipv6=1", "net.ipv6.conf.default.disable_ipv6=1"})
      if (!sh_or_explain({"ip", "netns", "exec", link_, "sysctl", "-q", "-w", key}, error_)) return;
  }
  // Every veth end is born inside its namespace (never on the host).
  if (!sh_or_explain({"ip", "link", "add", "robot0", "netns", robot_, "type", "veth", "peer", "name", robot_side(),
                      "netns", link_},
                     error_) ||
      !sh_or_explain(
          {"ip", "link", "add", "mec0", "netns", mec_, "type", "veth", "peer", "name", mec_side(), "netns", link_},
          error_))
    return;
  for (const auto& [ns, dev, ip] :
       {std::tuple{robot_, std::string("robot0"), robot_ip_}, std::tuple{mec_, std::string("mec0"), mec_ip_},
        std::tuple{link_, std::string(robot_side()), std::string()},
        std::tuple{link_, std::string(mec_side()), std::string()}}) {
    if (!sh_or_explain({"ip", "-n", ns, "link", "set", dev, "multicast", "off"}, error_)) return;
    if (!ip.empty() && !sh_or_explain({"ip", "-n", ns, "addr", "add", ip + "/24", "dev", dev}, error_)) return;
    if (!sh_or_explain({"ip", "-n", ns, "link", "set", dev, "up"}, error_)) return;
  }
  for (const auto& ns : {robot_, link_, mec_}) {
    if (!sh_or_explain({"ip", "-n", ns, "link", "set", "lo", "multicast", "off"}, error_) ||
        !sh_or_explain({"ip", "-n", ns, "link", "set", "lo", "up"}, error_))
      return;
  }
  for (const auto& [ns, dev] : {std::pair{robot_, std::string("robot0")}, std::pair{mec_, std::string("mec0")},
                                std::pair{link_, std::string(robot_side())}, std::pair{link_, std::string(mec_side())}})
    if (!wait_up(ns, dev, error_)) return;
}

NetnsLink::~NetnsLink() {
  // The emulator (link) and the stacks: kill what is left, then remove.
  for (const auto& ns : {robot_, link_, mec_}) {
    for (pid_t p : NetnsPair::pids(ns)) kill(p, SIGKILL);
    run({"ip", "netns", "del", ns}, {}, std::chrono::seconds(10));
  }
}

LoopbackNetns::LoopbackNetns(const std::string& tag) : name_("nr5g_l_" + tag + std::to_string(getpid())) {
  run({"ip", "netns", "del", name_}, {}, std::chrono::seconds(10));
  for (const std::vector<std::string>& argv :
       {std::vector<std::string>{"ip", "netns", "add", name_},
        std::vector<std::string>{"ip", "-n", name_, "link", "set", "lo", "multicast", "off"},
        std::vector<std::string>{"ip", "-n", name_, "link", "set", "lo", "up"}}) {
    const auto [code, out] = run(argv, {}, std::chrono::seconds(10));
    if (code != 0) {
      error_ = argv[3] + " failed: " + out;
      return;
    }
  }
}

LoopbackNetns::~LoopbackNetns() {
  for (pid_t p : NetnsPair::pids(name_)) kill(p, SIGKILL);
  run({"ip", "netns", "del", name_}, {}, std::chrono::seconds(10));
}

bool NetnsPair::sh(const std::vector<std::string>& argv) { return sh_or_explain(argv, error_); }

std::vector<std::string> NetnsPair::exec_in(const std::string& ns) { return {"ip", "netns", "exec", ns}; }

std::vector<pid_t> NetnsPair::pids(const std::string& ns) {
  const auto [code, out] = run({"ip", "netns", "pids", ns}, {}, std::chrono::seconds(10));
  std::vector<pid_t> v;
  if (code != 0) return v;
  std::istringstream is(out);
  long p = 0;
  while (is >> p) v.push_back(static_cast<pid_t>(p));
  return v;
}

bool can_create_netns() {
  if (geteuid() != 0) return false;
  const auto [code, out] = run({"ip", "netns", "list"}, {}, std::chrono::seconds(10));
  return code == 0;
}

}  // namespace nr5g::test
