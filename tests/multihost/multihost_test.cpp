// The two-host deployment (deploy/stacks/robot_host.yaml + mec_host.yaml)
// across two network namespaces joined by a veth pair: DDS over UDP only,
// once with unicast discovery peers, once through a Fast DDS Discovery
// Server that the MEC stack starts. The smoke scenario at 5x. Asserts that
// localization arrives on the robot side, the radio map and the ground
// truth on the MEC side, reports the delivered fraction of nr5g/imu across
// the link and the time until robot_sim saw all its (cross-host) readers,
// and checks every socket of every process is bound to its namespace's veth
// address (never 0.0.0.0, never the host's interfaces).
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "netns.hpp"
#include "process.hpp"

namespace {

using nr5g::test::NetnsPair;
using nr5g::test::Process;
namespace fs = std::filesystem;

constexpr int kImuSamples = 12001;  // smoke: 60 s at 200 Hz, stamps 0 .. 60 s inclusive

std::vector<std::string> in_ns(const std::string& ns, std::vector<std::string> argv) {
  auto v = NetnsPair::exec_in(ns);
  v.insert(v.end(), argv.begin(), argv.end());
  return v;
}

struct ProbeCount {
  long samples = -1;
  long instances = -1;
};

ProbeCount probe_count(const std::string& out, const std::string& topic) {
  std::smatch m;
  const std::regex re("probe " + topic + " samples ([0-9]+) instances ([0-9]+)");
  ProbeCount c;
  if (std::regex_search(out, m, re)) {
    c.samples = std::stol(m[1]);
    c.instances = std::stol(m[2]);
  }
  return c;
}

std::size_t lines_of(const std::string& path) {
  std::ifstream in(path);
  std::size_t n = 0;
  std::string l;
  while (std::getline(in, l)) ++n;
  return n;
}

/// Every process inside `ns` binds only `ip` (the discovery server may add
/// its listening address, which is `ip` too). Returns the offenders.
std::string foreign_sockets(const std::string& ns, const std::string& ip) {
  std::string bad;
  for (pid_t p : NetnsPair::pids(ns)) {
    std::ifstream comm("/proc/" + std::to_string(p) + "/comm");
    std::string name;
    std::getline(comm, name);
    for (const auto& a : nr5g::test::socket_addresses(p))
      if (a != ip) bad += name + "(" + std::to_string(p) + ")=" + a + " ";
  }
  return bad;
}

enum class Discovery { kUnicast, kServer };

void run_two_hosts(Discovery mode, const std::string& tag, int subnet, int domain) {
  if (!nr5g::test::can_create_netns()) GTEST_SKIP() << "needs root and iproute2 to create network namespaces";
  const auto t_test = std::chrono::steady_clock::now();
  NetnsPair net(tag, subnet);
  ASSERT_TRUE(net.ok()) << net.error();

  const std::string src = NR5G_SOURCE_DIR;
  const bool have_rem_mapper = access(nr5g::test::bin("rem_mapper").c_str(), X_OK) == 0;
  const std::string dir = testing::TempDir() + "/multihost_" + tag + "_" + std::to_string(getpid());
  fs::remove_all(dir);
  const std::string robot_dir = dir + "/robot", mec_dir = dir + "/mec";
  const std::string dom = std::to_string(domain);

  std::vector<std::string> common{"--set", "scenario=smoke", "--set", "domain=" + dom, "--set", "wait_timeout=45"};
  std::vector<std::string> mec_args{nr5g::test::bin("nr5g_launch"), src + "/deploy/stacks/mec_host.yaml",
                                    "--set", "local_address=" + net.mec_ip(), "--set", "peer_address=" + net.robot_ip(),
                                    "--set", "out=" + mec_dir + "/out", "--log-dir", mec_dir + "/logs",
                                    "--set", std::string("with_rem_mapper=") + (have_rem_mapper ? "true" : "false")};
  std::vector<std::string> robot_args{nr5g::test::bin("nr5g_launch"), src + "/deploy/stacks/robot_host.yaml",
                                      "--set", "local_address=" + net.robot_ip(), "--set", "peer_address=" + net.mec_ip(),
                                      "--set", "out=" + robot_dir + "/out", "--log-dir", robot_dir + "/logs",
                                      "--set", "rate=5",
                                      // the probes: nr5g/imu on the MEC, nr5g/localization on the robot
                                      "--set", "imu_readers=3",
                                      "--set", std::string("localization_readers=") + (have_rem_mapper ? "3" : "2")};
  mec_args.insert(mec_args.end(), common.begin(), common.end());
  robot_args.insert(robot_args.end(), common.begin(), common.end());
  if (mode == Discovery::kServer) {
    for (auto* a : {&mec_args, &robot_args})
      a->insert(a->end(), {"--set", "dds=discovery_server", "--set", "ds_address=" + net.mec_ip()});
    mec_args.insert(mec_args.end(), {"--set", "discovery_server=true"});
  }
  const std::string mec_xml = mec_dir + "/logs/run/dds_mec.xml";
  const std::string robot_xml = robot_dir + "/logs/run/dds_robot.xml";
  auto probe_args = [&](const std::string& xml, std::vector<std::string> topics) {
    std::vector<std::string> v{nr5g::test::bin("nr5g_topic_probe"), "--dds-profiles", xml, "--dds-participant",
                               "nr5g_multihost", "--domain", dom};
    for (auto& t : topics) v.insert(v.end(), {"--topic", t});
    return v;
  };

  // MEC first (any order works: robot_sim waits for its readers), then its probe.
  Process mec(in_ns(net.mec(), mec_args));
  ASSERT_TRUE(nr5g::test::eventually([&] { return fs::exists(mec_xml) || !mec.running(); }, std::chrono::seconds(10)))
      << mec.output();
  ASSERT_TRUE(mec.running()) << mec.output();
  Process mec_probe(in_ns(net.mec(), probe_args(mec_xml, {"nr5g/imu", "nr5g/radio_map", "nr5g/ground_truth"})));
  ASSERT_TRUE(nr5g::test::eventually([&] { return mec_probe.output().find("probe ready") != std::string::npos; },
                                     std::chrono::seconds(10)))
      << mec_probe.output();

  const auto t_robot = std::chrono::steady_clock::now();
  Process robot(in_ns(net.robot(), robot_args));
  ASSERT_TRUE(nr5g::test::eventually([&] { return fs::exists(robot_xml) || !robot.running(); }, std::chrono::seconds(10)))
      << robot.output();
  Process robot_probe(in_ns(net.robot(), probe_args(robot_xml, {"nr5g/localization"})));

  // Discovery: robot_sim reports each --wait as satisfied; the last one
  // (wheel_odom) means every reader on both hosts matched.
  double matched_s = -1;
  bool sockets_checked = false;
  std::string foreign;
  while (robot.running() && std::chrono::steady_clock::now() - t_robot < std::chrono::seconds(90)) {
    if (matched_s < 0 && robot.output().find("nr5g/wheel_odom: 2 reader(s) matched") != std::string::npos)
      matched_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_robot).count();
    if (matched_s >= 0 && !sockets_checked &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_robot).count() > matched_s + 2) {
      foreign = foreign_sockets(net.robot(), net.robot_ip()) + foreign_sockets(net.mec(), net.mec_ip());
      sockets_checked = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const int robot_code = robot.wait(std::chrono::seconds(30));
  const double robot_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_robot).count();
  ASSERT_EQ(robot_code, 0) << robot.output() << "\n--- mec:\n" << mec.output();

  // Let the last samples arrive, then stop the MEC side and the probes.
  std::this_thread::sleep_for(std::chrono::seconds(1));
  robot_probe.signal(SIGINT);
  mec_probe.signal(SIGINT);
  mec.signal(SIGINT);
  EXPECT_EQ(robot_probe.wait(std::chrono::seconds(15)), 0) << robot_probe.output();
  EXPECT_EQ(mec_probe.wait(std::chrono::seconds(15)), 0) << mec_probe.output();
  const int mec_code = mec.wait(std::chrono::seconds(30));
  EXPECT_EQ(mec_code, 130) << mec.output();  // interrupted: nothing on the MEC ends the stack

  const ProbeCount imu = probe_count(mec_probe.output(), "nr5g/imu");
  const ProbeCount map = probe_count(mec_probe.output(), "nr5g/radio_map");
  const ProbeCount gt = probe_count(mec_probe.output(), "nr5g/ground_truth");
  const ProbeCount loc = probe_count(robot_probe.output(), "nr5g/localization");
  const double imu_fraction = static_cast<double>(imu.samples) / kImuSamples;
  const std::size_t eval_loc = lines_of(mec_dir + "/out/smoke/default/localization.tum");
  std::printf("[ multihost ] %s: imu delivered across the link %ld / %d = %.4f; localization on the robot %ld, "
              "recorded on the MEC %zu; ground truth on the MEC %ld; radio map tiles on the MEC %ld (%s); "
              "all readers matched %.2f s after the robot stack started; robot stack %.1f s; test %.1f s\n",
              tag.c_str(), imu.samples, kImuSamples, imu_fraction, loc.samples, eval_loc, gt.samples, map.instances,
              have_rem_mapper ? "rem_mapper running" : "rem_mapper not built", matched_s, robot_s,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t_test).count());
  testing::Test::RecordProperty("imu_fraction", std::to_string(imu_fraction));
  testing::Test::RecordProperty("matched_s", std::to_string(matched_s));

  EXPECT_TRUE(sockets_checked) << robot.output();
  EXPECT_EQ(foreign, "") << "sockets bound outside the namespace's veth address";
  EXPECT_GE(matched_s, 0) << robot.output();
  // Reliable, volatile, matched before robot_sim started: nothing may be lost.
  EXPECT_EQ(imu.samples, kImuSamples) << mec_probe.output();
  EXPECT_EQ(gt.samples, kImuSamples) << mec_probe.output();
  // factor_graph publishes at the IMU rate once initialised; the robot-side
  // probe and the MEC's evaluator both receive it.
  EXPECT_GT(loc.samples, kImuSamples / 2) << robot_probe.output() << robot.output();
  EXPECT_GT(eval_loc, static_cast<std::size_t>(kImuSamples / 2)) << mec.output();
  if (!testing::Test::HasFailure()) fs::remove_all(dir);  // kept for a look when something failed
  if (!have_rem_mapper)
    GTEST_SKIP() << "rem_mapper is not built yet: the nr5g/radio_map assertion did not run (the rest passed)";
  EXPECT_GT(map.instances, 0) << mec_probe.output() << mec.output();
}

}  // namespace

TEST(Multihost, UnicastPeersAcrossVethDeliverLocalizationAndRadioMap) {
  run_two_hosts(Discovery::kUnicast, "uc", 1, 141);
}

TEST(DiscoveryServer, ServerOnMecDeliversLocalizationAndRadioMap) {
  run_two_hosts(Discovery::kServer, "ds", 2, 142);
}
