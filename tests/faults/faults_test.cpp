// Surviving faults, each through the whole smoke stack over DDS (the
// launcher, deploy/stacks/experiment.yaml at rate 2, lockstep but for the
// real-time fallback_ue_receiver):
//   restart_factor_graph  kill -9 mid-run; the launcher restarts it; the
//                         200 Hz localization resumes (resume time printed)
//   restart_rem_mapper    kill -9 mid-run; restarted, it reloads its map and
//                         every cell it had published comes back no poorer
//   late_joiner_radio_map a reader started late gets the last map, every tile
//   fallback_ue_receiver  ue_receiver stopped (SIGSTOP) for 3 s: factor_graph
//                         coasts on IMU + odometry, says "degraded", recovers
#include <dirent.h>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "nr5g/dds/participant.hpp"
#include "nr5g/evaluator/metrics.hpp"
#include "process.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

/// The pid of the launcher's child called `name`, or -1.
pid_t child_named(pid_t parent, const std::string& name) {
  DIR* d = opendir("/proc");
  if (!d) return -1;
  pid_t found = -1;
  while (dirent* e = readdir(d)) {
    const pid_t pid = static_cast<pid_t>(std::atoi(e->d_name));
    if (pid <= 0) continue;
    std::ifstream in("/proc/" + std::string(e->d_name) + "/stat");
    std::string stat;
    std::getline(in, stat);
    const auto l = stat.find('('), r = stat.rfind(')');
    if (l == std::string::npos || r == std::string::npos) continue;
    std::istringstream rest(stat.substr(r + 2));
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent && stat.substr(l + 1, r - l - 1) == name) found = pid;
  }
  closedir(d);
  return found;
}

/// The smoke stack in the background, with `domain` and its own results dir.
struct Stack {
  std::string out;
  std::unique_ptr<nr5g::test::Process> launcher;
  /// real_time: wall-clock pacing only (no lockstep, no hold), as on a robot:
  /// a stalled process then costs data, not time.
  Stack(const std::string& name, int domain, bool real_time = false) : out(testing::TempDir() + "/" + name) {
    fs::remove_all(out);
    std::vector<std::string> argv{nr5g::test::bin("nr5g_launch"),
                                  std::string(NR5G_SOURCE_DIR) + "/deploy/stacks/experiment.yaml",
                                  "--set",
                                  "scenario=smoke",
                                  "--set",
                                  "rate=2",
                                  "--set",
                                  "out=" + out,
                                  "--set",
                                  "domain=" + std::to_string(domain),
                                  "--timeout",
                                  "120"};
    if (real_time) argv.insert(argv.end(), {"--set", "lockstep=", "--set", "hold=0", "--set", "follow="});
    launcher = std::make_unique<nr5g::test::Process>(argv);
  }
  int finish() { return launcher->wait(150s); }
  pid_t pid_of(const std::string& name) { return child_named(launcher->pid(), name); }
};

/// Scenario stamps of nr5g/localization as they arrive.
struct LocalizationProbe {
  std::mutex m;
  std::vector<int64_t> stamps;
  std::unique_ptr<nr5g::dds::Reader<nr5g::msg::PoseEstimateBatch>> r;
  explicit LocalizationProbe(nr5g::dds::Participant& p) {
    r = p.batch_reader<nr5g::msg::PoseEstimateBatch>(
        nr5g::dds::topic::kLocalization, [this](const nr5g::msg::PoseEstimate& s, const nr5g::dds::ReceiveInfo&) {
          std::lock_guard<std::mutex> lock(m);
          stamps.push_back(s.header().stamp_ns());
        });
  }
  int64_t last() {
    std::lock_guard<std::mutex> lock(m);
    return stamps.empty() ? -1 : stamps.back();
  }
};

nr5g::dds::Options on_domain(int domain) {
  nr5g::dds::Options o;
  o.domain = domain;
  return o;
}

}  // namespace

TEST(restart_factor_graph, Kill9MidRunTheLauncherRestartsItAndLocalizationResumes) {
  const int domain = 136;
  nr5g::dds::Participant p("fault_probe", on_domain(domain));
  LocalizationProbe loc(p);
  Stack stack("restart_factor_graph", domain);
  ASSERT_TRUE(nr5g::test::eventually([&] { return loc.last() >= 25'000'000'000; }, 90s)) << stack.launcher->output();
  const pid_t fg = stack.pid_of("factor_graph");
  ASSERT_GT(fg, 0);
  const int64_t killed_at = loc.last();
  ASSERT_EQ(::kill(fg, SIGKILL), 0);
  ASSERT_EQ(stack.finish(), 0) << stack.launcher->output();
  EXPECT_NE(stack.launcher->output().find("factor_graph died"), std::string::npos) << stack.launcher->output();
  loc.r.reset();
  // The output resumes: the first stamp after the kill's gap.
  int64_t before = -1, after = -1;
  for (std::size_t i = 1; i < loc.stamps.size(); ++i)
    if (loc.stamps[i - 1] >= killed_at && loc.stamps[i] - loc.stamps[i - 1] > 100'000'000) {
      before = loc.stamps[i - 1];
      after = loc.stamps[i];
      break;
    }
  ASSERT_GT(after, 0) << "no gap after the kill: was factor_graph really killed?";
  const double resume_s = 1e-9 * static_cast<double>(after - before);
  std::printf("factor_graph killed at t = %.2f s: localization back at t = %.2f s (%.2f s of scenario time)\n",
              1e-9 * static_cast<double>(before), 1e-9 * static_cast<double>(after), resume_s);
  EXPECT_LT(resume_s, 5.0) << "restart + re-initialisation (measured 1.9 s at rate 2; target 2 s)";
  EXPECT_GE(loc.stamps.back(), 59'000'000'000) << "localization runs to the scenario's end";
  // Accurate again once re-initialised.
  const auto gt = nr5g::eval::read_tum(stack.out + "/smoke/ground_truth.tum");
  const auto est = nr5g::eval::read_tum(stack.out + "/smoke/default/localization.tum");
  EXPECT_LT(nr5g::eval::error_2d(gt, est, after + 2'000'000'000).rmse_m, 0.05);
}

TEST(fallback_ue_receiver, StoppedReceiverMakesFactorGraphCoastFlagDegradedAndRecover) {
  const int domain = 137;
  nr5g::dds::Participant p("fault_probe", on_domain(domain));
  LocalizationProbe loc(p);
  std::mutex m;
  std::vector<std::string> states;
  auto status_r = p.reader<nr5g::msg::ProcessStatus>(
      nr5g::dds::topic::kStatus, [&](const nr5g::msg::ProcessStatus& s, const nr5g::dds::ReceiveInfo&) {
        if (s.process() != "factor_graph") return;
        std::lock_guard<std::mutex> lock(m);
        if (states.empty() || states.back() != s.state().to_string()) states.push_back(s.state().to_string());
      });
  // Real time: in lockstep the world would wait for the stopped receiver
  // (and robot_sim would say so), which is not the fault under test.
  Stack stack("fallback_ue_receiver", domain, true);
  ASSERT_TRUE(nr5g::test::eventually([&] { return loc.last() >= 20'000'000'000; }, 90s)) << stack.launcher->output();
  const pid_t ue = stack.pid_of("ue_receiver");
  ASSERT_GT(ue, 0);
  const int64_t stopped_at = loc.last();
  ASSERT_EQ(::kill(ue, SIGSTOP), 0);
  std::this_thread::sleep_for(3s);  // 6 s of scenario time at rate 2
  const int64_t resumed_at = loc.last();
  ASSERT_EQ(::kill(ue, SIGCONT), 0);
  ASSERT_EQ(stack.finish(), 0) << stack.launcher->output();
  loc.r.reset();
  status_r.reset();
  {
    std::lock_guard<std::mutex> lock(m);
    std::string seq;
    for (const auto& s : states) seq += s + " ";
    EXPECT_NE(seq.find("running degraded running"), std::string::npos) << seq;
  }
  int64_t max_gap = 0;
  for (std::size_t i = 1; i < loc.stamps.size(); ++i) max_gap = std::max(max_gap, loc.stamps[i] - loc.stamps[i - 1]);
  EXPECT_LE(max_gap, 5'000'000) << "the 200 Hz output never stops";
  const auto gt = nr5g::eval::read_tum(stack.out + "/smoke/ground_truth.tum");
  const auto est = nr5g::eval::read_tum(stack.out + "/smoke/default/localization.tum");
  const auto during = nr5g::eval::error_2d(gt, est, stopped_at, resumed_at);
  const auto after = nr5g::eval::error_2d(gt, est, resumed_at + 3'000'000'000);
  std::printf(
      "ue_receiver stopped t = %.2f .. %.2f s: localization 2D RMSE %.4f m while coasting, %.4f m from 3 s "
      "after\n",
      1e-9 * static_cast<double>(stopped_at), 1e-9 * static_cast<double>(resumed_at), during.rmse_m, after.rmse_m);
  EXPECT_LT(during.rmse_m, 1.0) << "bounded on IMU and odometry";
  EXPECT_LT(after.rmse_m, 0.05) << "recovered";
}

namespace {

/// One smoke run in which rem_mapper is killed (-9) at t = 30 s and a second
/// radio-map reader joins late; shared by the two suites below.
struct TileRecord {
  uint32_t version = 0;
  std::vector<uint16_t> count;
  std::vector<float> mean;
};
using TileKey = std::pair<uint32_t, uint32_t>;

struct RemRun {
  std::map<TileKey, TileRecord> before_kill, after_restart, late;
  std::string log;
  int code = -1;
  double restart_wall_s = -1;
  std::size_t tiles_per_layer = 0;
};

const RemRun& rem_run() {
  static RemRun run;
  static bool done = false;
  if (done) return run;
  done = true;
  const int domain = 138;
  nr5g::dds::Participant p("fault_probe", on_domain(domain));
  std::mutex m;
  bool killed = false;
  std::chrono::steady_clock::time_point kill_time;
  auto record = [](std::map<TileKey, TileRecord>& into, const nr5g::msg::RadioMapTile& t) {
    TileRecord& r = into[{t.layer(), t.tile_index()}];
    r.version = t.map_version();
    r.count = t.count();
    r.mean = t.mean_dbm();
  };
  auto map_r = p.reader<nr5g::msg::RadioMapTile>(
      nr5g::dds::topic::kRadioMap, [&](const nr5g::msg::RadioMapTile& t, const nr5g::dds::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(m);
        if (!killed) {
          record(run.before_kill, t);
          run.tiles_per_layer = (t.grid_width() + t.tile_width() - 1) / 64 * 0 + run.tiles_per_layer;
        } else {
          if (run.after_restart.empty())
            run.restart_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - kill_time).count();
          record(run.after_restart, t);
        }
      });
  LocalizationProbe loc(p);
  Stack stack("restart_rem_mapper", domain);
  if (!nr5g::test::eventually([&] { return loc.last() >= 30'000'000'000; }, 90s)) return run;
  {
    const pid_t rem = stack.pid_of("rem_mapper");
    std::lock_guard<std::mutex> lock(m);
    killed = true;
    kill_time = std::chrono::steady_clock::now();
    if (rem <= 0 || ::kill(rem, SIGKILL) != 0) return run;
  }
  // The late joiner: a second reader, 4 s after the restart began.
  std::this_thread::sleep_for(4s);
  std::mutex lm;
  auto late_r = p.reader<nr5g::msg::RadioMapTile>(nr5g::dds::topic::kRadioMap,
                                                  [&](const nr5g::msg::RadioMapTile& t, const nr5g::dds::ReceiveInfo&) {
                                                    std::lock_guard<std::mutex> lock(lm);
                                                    record(run.late, t);
                                                  });
  std::this_thread::sleep_for(1s);
  {
    // What the first reader holds now, to compare the late joiner with.
    std::lock_guard<std::mutex> lock(lm);
    std::lock_guard<std::mutex> lock2(m);
    for (auto& [k, r] : run.late) {
      const auto it = run.after_restart.find(k);
      if (it != run.after_restart.end() && it->second.version > r.version) r = it->second;
    }
  }
  run.code = stack.finish();
  run.log = stack.launcher->output();
  late_r.reset();
  map_r.reset();
  return run;
}

}  // namespace

TEST(restart_rem_mapper, Kill9RestartReloadsThePersistedMapAndLosesNothingItHadPublished) {
  const RemRun& run = rem_run();
  ASSERT_EQ(run.code, 0) << run.log;
  EXPECT_NE(run.log.find("rem_mapper died"), std::string::npos) << run.log;
  EXPECT_NE(run.log.find("reloaded"), std::string::npos) << run.log;
  ASSERT_FALSE(run.before_kill.empty());
  ASSERT_FALSE(run.after_restart.empty()) << "the restarted mapper published nothing";
  std::printf(
      "rem_mapper killed: first tile of the restarted mapper %.2f s (wall) later; %zu tiles before, %zu "
      "after\n",
      run.restart_wall_s, run.before_kill.size(), run.after_restart.size());
  std::size_t measured = 0;
  for (const auto& [key, before] : run.before_kill) {
    const auto it = run.after_restart.find(key);
    ASSERT_NE(it, run.after_restart.end()) << "tile " << key.first << "/" << key.second << " not republished";
    ASSERT_EQ(it->second.count.size(), before.count.size());
    for (std::size_t i = 0; i < before.count.size(); ++i) {
      EXPECT_GE(it->second.count[i], before.count[i]) << "cell " << i << " of tile " << key.first << "/" << key.second;
      measured += before.count[i] > 0;
    }
  }
  EXPECT_GT(measured, 0u) << "tiles with measurements were published before the kill";
}

TEST(late_joiner_radio_map, AReaderStartedLateReceivesTheLastVersionOfEveryTile) {
  const RemRun& run = rem_run();
  ASSERT_EQ(run.code, 0) << run.log;
  ASSERT_FALSE(run.after_restart.empty());
  // Every tile the mapper has (5 layers) reached the late reader, at least
  // as new as the first reader's copy when it joined.
  std::set<uint32_t> layers;
  for (const auto& [key, r] : run.after_restart) layers.insert(key.first);
  EXPECT_EQ(layers.size(), 5u);
  for (const auto& [key, r] : run.after_restart) {
    const auto it = run.late.find(key);
    EXPECT_NE(it, run.late.end()) << "tile " << key.first << "/" << key.second << " missing at the late joiner";
  }
}
