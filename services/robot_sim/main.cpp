// robot_sim: the world (the paper's Gazebo replaced). Publishes ground truth
// (200 Hz), IMU (200 Hz) and wheel odometry (50 Hz) from the simulation core
// or from recorded CSV logs, paced in scenario time at a rate factor.
#include <algorithm>
#include <condition_variable>
#include <sstream>
#include <thread>
#include <variant>

#include "nr5g/common/progress_gate.hpp"
#include "nr5g/common/shutdown.hpp"
#include "nr5g/dds/eigen_msg.hpp"
#include "nr5g/dds/service.hpp"
#include "nr5g/dds/status.hpp"
#include "nr5g/pipeline/run_config.hpp"
#include "nr5g/robot_sim/csv_log.hpp"
#include "nr5g/robot_sim/sim_source.hpp"
#include "nr5g/robot_sim/trajectory.hpp"

int main(int argc, char** argv) {
  nr5g::dds::Service service("robot_sim", "nr5g-sam robot_sim: ground truth, IMU and wheel odometry");
  double rate = 1.0;
  double burst_ms = 0.0;
  double duration_s = 0.0;
  std::string replay_dir;
  std::string lockstep;
  double lead_s = 0.2;
  double stall_s = 3.0;
  auto& cli = service.cli();
  cli.add_option("--rate,-r", rate, "rate factor: scenario seconds per wall second (0 = as fast as possible)")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  cli.add_option("--burst-ms", burst_ms,
                 "publish in bursts: samples due within this much wall time go out together (at most this late; "
                 "fewer wake-ups downstream at high rate factors; 0 = each at its own time)")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  cli.add_option("--duration", duration_s, "stop after this much scenario time, s (default: the scenario's duration_s)")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--replay", replay_dir, "replay ground_truth.csv, imu.csv, wheel_odom.csv from DIR");
  cli.add_option("--lockstep", lockstep,
                 "comma-separated processes to pace by (nr5g/progress): a sample stamped t goes out only when each "
                 "has got to t - lead, so nothing is dropped because a consumer is busy (empty: pace by the wall "
                 "clock only; docs/running.md)");
  std::string start_with;
  bool start_with_set = false;
  cli.add_option_function<std::string>(
      "--start-with",
      [&](const std::string& v) {
        start_with = v;
        start_with_set = true;
      },
      "comma-separated processes that must be there before the first sample: each has said it is ready "
      "(nr5g/progress) and every reader it announces of ground truth, IMU and odometry is matched (default: "
      "the --lockstep processes; empty: none)");
  cli.add_option("--lead", lead_s, "lockstep: how far (scenario s) the world may run ahead of the slowest process")
      ->check(CLI::Range(0.01, 10.0))
      ->capture_default_str();
  cli.add_option("--stall", stall_s,
                 "lockstep: a process not heard on nr5g/progress for this much wall time (each one repeats its "
                 "progress every 0.5 s) is taken as gone and not waited for until it reports again, s")
      ->check(CLI::Range(1.5, 600.0))
      ->capture_default_str();

  return service.run(argc, argv, [&](const nr5g::Scenario& scenario) {
    // Parse (and so validate) the configuration before touching DDS.
    const auto run = nr5g::pipeline::parse_run_config(scenario);  // every section, checked once
    const nr5g::sim::RobotSimConfig& cfg = run.sim;
    std::unique_ptr<nr5g::sim::SensorSource> source;
    nr5g::time::Ns end_ns = 0;
    if (replay_dir.empty()) {
      source = nr5g::sim::make_sim_source(cfg);
      end_ns = nr5g::sim::Trajectory(cfg).duration_ns();
      spdlog::info("simulating {}: {:.1f} s of scenario time", scenario.name, nr5g::time::to_sec(end_ns));
    } else {
      source = nr5g::sim::make_csv_replay_source(replay_dir);
      spdlog::info("replaying {}", replay_dir);
    }
    if (duration_s <= 0.0) duration_s = scenario.duration_s;
    if (duration_s > 0.0)
      end_ns = end_ns > 0 ? std::min(end_ns, nr5g::time::from_sec(duration_s)) : nr5g::time::from_sec(duration_s);

    auto names = [](const std::string& list) {
      std::vector<std::string> out;
      std::stringstream ss(list);
      for (std::string name; std::getline(ss, name, ',');)
        if (!name.empty()) out.push_back(name);
      return out;
    };
    nr5g::time::ProgressGate gate(names(lockstep), nr5g::time::from_sec(lead_s), nr5g::time::from_sec(stall_s));
    // The start: only the readiness and the announced inputs of these count.
    nr5g::time::ProgressGate start_gate(names(start_with_set ? start_with : lockstep), nr5g::time::from_sec(lead_s),
                                        nr5g::time::from_sec(stall_s));
    std::mutex gate_mutex;
    std::condition_variable gate_cv;

    nr5g::dds::Participant participant("robot_sim", service.args().dds);
    nr5g::dds::StatusPublisher status(participant);
    std::unique_ptr<nr5g::dds::Reader<nr5g::msg::Progress>> progress_r;
    if (gate.enabled() || start_gate.enabled())
      progress_r = participant.reader<nr5g::msg::Progress>(
          nr5g::dds::topic::kProgress, [&](const nr5g::msg::Progress& m, const nr5g::dds::ReceiveInfo&) {
            {
              std::lock_guard<std::mutex> lock(gate_mutex);
              const auto now = nr5g::time::steady_now_ns();
              std::vector<std::string> inputs;
              for (const auto& t : m.inputs()) inputs.emplace_back(t);
              std::vector<uint32_t> matched(m.inputs_matched().begin(), m.inputs_matched().end());
              const bool used = start_gate.report(m.process().to_string(), m.header().stamp_ns(), now, inputs, matched);
              if (!gate.report(m.process().to_string(), m.header().stamp_ns(), now) && !used) return;
            }
            gate_cv.notify_all();
          });
    auto gt_w = participant.batch_writer<nr5g::msg::GroundTruthBatch>(nr5g::dds::topic::kGroundTruth);
    auto imu_w = participant.batch_writer<nr5g::msg::ImuBatch>(nr5g::dds::topic::kImu);
    auto odom_w = participant.batch_writer<nr5g::msg::WheelOdomBatch>(nr5g::dds::topic::kWheelOdom);
    // One message per topic and burst: what is due together goes out together.
    // A burst ends when the pacer has to wait, or (rate 0, or a very high
    // rate) when one topic's batch is full: all topics then go out together,
    // so they stay within one batch (64 IMU samples, 0.32 s) of each other.
    // Odometry first: a consumer then has the burst's velocities before it
    // predicts through the burst's IMU samples (the EKF holds a velocity
    // until its prediction reaches the velocity's stamp).
    auto publish_burst = [&] {
      odom_w->publish();
      imu_w->publish();
      gt_w->publish();
    };

    if (!service.wait_for_readers(participant)) return nr5g::shutdown_requested() ? 0 : 4;
    if (start_gate.enabled()) {
      // Every process of the stack must be there before the first sample,
      // its readers matched by our writers: one that joins later misses the
      // start (volatile streams). A reader it has created is not yet one
      // our writer has matched, so its ready alone is not enough.
      auto unmatched = [&] {
        std::string out;
        for (const auto& [w, topic] :
             {std::pair<int, const char*>{gt_w->matched(), nr5g::dds::topic::kGroundTruth.name},
              {imu_w->matched(), nr5g::dds::topic::kImu.name},
              {odom_w->matched(), nr5g::dds::topic::kWheelOdom.name}}) {
          const std::size_t want = start_gate.readers_of(topic);
          if (static_cast<std::size_t>(w) < want)
            out += fmt::format("{}{} ({} of {} readers)", out.empty() ? "" : ", ", topic, w, want);
          // ... and each of those readers has matched our writer (their ready heartbeat says).
          if (const std::string n = start_gate.not_matching(topic); !n.empty())
            out += fmt::format("{}{} (not yet matched by {})", out.empty() ? "" : ", ", topic, n);
        }
        return out;
      };
      const auto deadline =
          std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                 std::chrono::duration<double>(service.args().wait_timeout_s));
      std::unique_lock<std::mutex> lock(gate_mutex);
      bool there = false;
      while (!nr5g::shutdown_requested() && std::chrono::steady_clock::now() < deadline) {
        if ((there = start_gate.all_reported() && unmatched().empty())) break;
        gate_cv.wait_for(lock, std::chrono::milliseconds(20));  // matches are not notified: poll
      }
      if (nr5g::shutdown_requested()) return 0;
      if (!there) {
        if (!start_gate.all_reported())
          spdlog::error("--start-with: no nr5g/progress from {} after {:.0f} s: giving up", start_gate.missing(),
                        service.args().wait_timeout_s);
        else
          spdlog::error("--start-with: readers announced but not matched after {:.0f} s: {}: giving up",
                        service.args().wait_timeout_s, unmatched());
        return 4;
      }
      spdlog::info("start: {} ready, their {} IMU, {} odometry and {} ground-truth readers matched",
                   start_with_set ? start_with : lockstep, start_gate.readers_of(nr5g::dds::topic::kImu.name),
                   start_gate.readers_of(nr5g::dds::topic::kWheelOdom.name),
                   start_gate.readers_of(nr5g::dds::topic::kGroundTruth.name));
    }
    if (gate.enabled()) spdlog::info("lockstep: paced by {} ({} s lead)", lockstep, lead_s);
    status.set_state("running");
    // Lockstep: wait until every paced process has got to t - lead. Waits in
    // short slices, so a stall (an idle process) is noticed and shutdown too.
    nr5g::time::Ns gate_wait_ns = 0;
    auto wait_gate = [&](nr5g::time::Ns t) {
      if (!gate.enabled()) return;
      std::unique_lock<std::mutex> lock(gate_mutex);
      const auto w0 = nr5g::time::steady_now_ns();
      const uint64_t stalls0 = gate.stalls();
      // A process that is heard but does not move is waited for (it is busy
      // or starved, not gone); every 10 s of that is logged, with everyone's
      // progress, so a hang shows (the launcher's --timeout ends it).
      auto next_note = w0 + nr5g::time::from_sec(10.0);
      while (!gate.open(t, nr5g::time::steady_now_ns()) && !nr5g::shutdown_requested()) {
        gate_cv.wait_for(lock, std::chrono::milliseconds(50));
        if (const auto now = nr5g::time::steady_now_ns(); now >= next_note) {
          next_note = now + nr5g::time::from_sec(10.0);
          const std::string h = gate.holder(t);
          spdlog::warn(
              "lockstep: waiting at t = {:.2f} s for {} for {:.0f} s (its progress has not moved for "
              "{:.0f} s; it is still heard); progress: {}",
              nr5g::time::to_sec(t), h, nr5g::time::to_sec(now - w0), nr5g::time::to_sec(gate.unmoved_for(h, now)),
              gate.progress_summary());
        }
      }
      gate_wait_ns += nr5g::time::steady_now_ns() - w0;
      if (gate.stalls() > stalls0)
        spdlog::warn(
            "lockstep: at t = {:.2f} s a process was not heard for {:.1f} s: gone, not waited for until it "
            "reports again (so far: {}; progress: {})",
            nr5g::time::to_sec(t), stall_s, gate.stall_summary(), gate.progress_summary());
    };

    nr5g::time::Pacer pacer(rate, static_cast<nr5g::time::Ns>(burst_ms * 1e6));
    bool started = false;
    nr5g::msg::GroundTruth gt;
    nr5g::msg::Imu imu;
    nr5g::msg::WheelOdom odom;
    gt.robot_id(scenario.robot_id);
    imu.robot_id(scenario.robot_id);
    odom.robot_id(scenario.robot_id);
    uint64_t published = 0;
    int next_progress = 1;
    nr5g::time::Ns last_ns = 0;
    while (auto ev = source->next()) {
      const nr5g::time::Ns t = nr5g::sim::stamp_of(*ev);
      if (end_ns > 0 && t > end_ns) break;
      if (!started) {
        pacer.start(t);
        started = true;
      }
      if (!pacer.ready(t)) {
        publish_burst();
        pacer.wait_until(t);
      }
      if (gate.enabled()) {
        bool open_now;
        {
          std::lock_guard<std::mutex> lock(gate_mutex);
          open_now = gate.open(t, nr5g::time::steady_now_ns());
        }
        if (!open_now) {
          publish_burst();  // what is out already lets the slowest get on
          wait_gate(t);
        }
      }
      if (nr5g::shutdown_requested()) break;
      status.set_scenario_time(t);
      last_ns = t;
      if (const auto* s = std::get_if<nr5g::sim::TruthSample>(&*ev)) {
        gt.header().stamp_ns(t);
        gt.p_BinW(nr5g::dds::to_msg(s->p_BinW));
        gt.q_BtoW(nr5g::dds::to_msg(s->q_BtoW));
        gt.v_BinW(nr5g::dds::to_msg(s->v_BinW));
        gt.w_BinB(nr5g::dds::to_msg(s->w_BinB));
        gt.a_BinW(nr5g::dds::to_msg(s->a_BinW));
        gt_w->add(gt);
      } else if (const auto* i = std::get_if<nr5g::sim::ImuSample>(&*ev)) {
        imu.header().stamp_ns(t);
        imu.f_B(nr5g::dds::to_msg(i->f_B));
        imu.w_B(nr5g::dds::to_msg(i->w_B));
        imu_w->add(imu);
      } else if (const auto* o = std::get_if<nr5g::sim::OdomSample>(&*ev)) {
        odom.header().stamp_ns(t);
        odom.v_B(nr5g::dds::to_msg(o->v_B));
        odom.w_B(nr5g::dds::to_msg(o->w_B));
        odom.v_sigma_mps(o->v_sigma_mps);
        odom.w_sigma_radps(o->w_sigma_radps);
        odom_w->add(odom);
      }
      ++published;
      if (std::max({gt_w->pending(), imu_w->pending(), odom_w->pending()}) + 1 >= nr5g::msg::MAX_BATCH) publish_burst();
      if (end_ns > 0 && t >= end_ns * next_progress / 10) {
        if (gate.enabled())
          spdlog::info("{:3d} %  t = {:7.1f} s  ({} samples, {:.1f} s waiting for the slowest)", next_progress * 10,
                       nr5g::time::to_sec(t), published, nr5g::time::to_sec(gate_wait_ns));
        else
          spdlog::info("{:3d} %  t = {:7.1f} s  ({} samples, {:.3f} s behind schedule)", next_progress * 10,
                       nr5g::time::to_sec(t), published, pacer.lag_s(t));
        ++next_progress;
      }
    }
    status.set_state("stopping");
    publish_burst();
    // Reliable readers get everything before we leave.
    const bool acked = gt_w->flush(5.0) && imu_w->flush(5.0) && odom_w->flush(5.0);
    spdlog::info("published {} samples up to t = {:.2f} s{}", published, nr5g::time::to_sec(last_ns),
                 acked ? "" : " (some readers did not acknowledge everything)");
    if (gate.enabled())
      spdlog::info(
          "lockstep: {:.1f} s waiting for the slowest process; processes gone (not heard) and not waited for: {}; "
          "restarted processes rejoined: {}",
          nr5g::time::to_sec(gate_wait_ns), gate.stall_summary(), gate.rejoins());
    return 0;
  });
}
