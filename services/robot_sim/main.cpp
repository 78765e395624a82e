// robot_sim: the world (the paper's Gazebo replaced). Publishes ground truth
// (200 Hz), IMU (200 Hz) and wheel odometry (50 Hz) from the simulation core
// or from recorded CSV logs, paced in scenario time at a rate factor.
#include <thread>
#include <variant>

#include "nr5g/common/shutdown.hpp"
#include "nr5g/dds/service.hpp"
#include "nr5g/dds/status.hpp"
#include "nr5g/robot_sim/csv_log.hpp"
#include "nr5g/robot_sim/sim_source.hpp"
#include "nr5g/robot_sim/trajectory.hpp"

namespace {

nr5g::msg::Vector3 v3(const Eigen::Vector3d& v) {
  nr5g::msg::Vector3 m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}

nr5g::msg::Quaternion q4(const Eigen::Quaterniond& q) {
  nr5g::msg::Quaternion m;
  m.x(q.x());
  m.y(q.y());
  m.z(q.z());
  m.w(q.w());
  return m;
}

struct WaitSpec {
  std::string topic;
  int count;
};

WaitSpec parse_wait(const std::string& s) {
  const auto colon = s.rfind(':');
  if (colon == std::string::npos || colon == 0)
    throw nr5g::config::ConfigError("--wait '" + s + "': expected TOPIC:COUNT, e.g. nr5g/imu:1");
  try {
    const int n = std::stoi(s.substr(colon + 1));
    if (n < 1) throw std::invalid_argument("");
    return {s.substr(0, colon), n};
  } catch (const std::exception&) {
    throw nr5g::config::ConfigError("--wait '" + s + "': COUNT must be an integer >= 1");
  }
}

}  // namespace

int main(int argc, char** argv) {
  nr5g::dds::Service service("robot_sim", "nr5g-sam robot_sim: ground truth, IMU and wheel odometry");
  double rate = 1.0;
  double duration_s = 0.0;
  double wait_timeout_s = 60.0;
  std::string replay_dir;
  std::vector<std::string> waits;
  auto& cli = service.cli();
  cli.add_option("--rate,-r", rate, "rate factor: scenario seconds per wall second (0 = as fast as possible)")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  cli.add_option("--duration", duration_s, "stop after this much scenario time, s (default: the scenario's duration_s)")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--replay", replay_dir, "replay ground_truth.csv, imu.csv, wheel_odom.csv from DIR");
  cli.add_option("--wait", waits, "before starting, wait until TOPIC has COUNT matched readers (TOPIC:COUNT)");
  cli.add_option("--wait-timeout", wait_timeout_s, "give up waiting after this many wall seconds")
      ->capture_default_str();

  return service.run(argc, argv, [&](const nr5g::Scenario& scenario) {
    std::vector<WaitSpec> wait_specs;
    for (const auto& w : waits) wait_specs.push_back(parse_wait(w));
    // Parse (and so validate) the configuration before touching DDS.
    const nr5g::sim::RobotSimConfig cfg = nr5g::sim::parse_robot_sim_config(scenario.root);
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
    if (duration_s > 0.0) end_ns = end_ns > 0 ? std::min(end_ns, nr5g::time::from_sec(duration_s)) : nr5g::time::from_sec(duration_s);

    nr5g::dds::Participant participant("robot_sim", service.args().dds);
    nr5g::dds::StatusPublisher status(participant);
    auto gt_w = participant.writer<nr5g::msg::GroundTruth>(nr5g::dds::topic::kGroundTruth);
    auto imu_w = participant.writer<nr5g::msg::Imu>(nr5g::dds::topic::kImu);
    auto odom_w = participant.writer<nr5g::msg::WheelOdom>(nr5g::dds::topic::kWheelOdom);

    auto matched = [&](const std::string& topic) {
      if (topic == gt_w->topic()) return gt_w->matched();
      if (topic == imu_w->topic()) return imu_w->matched();
      if (topic == odom_w->topic()) return odom_w->matched();
      throw nr5g::config::ConfigError("--wait: robot_sim does not publish '" + topic + "'");
    };
    const nr5g::time::Ns wait_start = nr5g::time::steady_now_ns();
    for (const auto& w : wait_specs) {
      while (matched(w.topic) < w.count) {
        if (nr5g::shutdown_requested()) return 0;
        if (nr5g::time::to_sec(nr5g::time::steady_now_ns() - wait_start) > wait_timeout_s) {
          spdlog::error("{} has {} of {} expected readers after {:.0f} s: giving up", w.topic, matched(w.topic),
                        w.count, wait_timeout_s);
          return 4;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    }
    status.set_state("running");

    nr5g::time::Pacer pacer(rate);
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
      pacer.wait_until(t);
      if (nr5g::shutdown_requested()) break;
      status.set_scenario_time(t);
      last_ns = t;
      if (const auto* s = std::get_if<nr5g::sim::TruthSample>(&*ev)) {
        gt.header().stamp_ns(t);
        gt.p_BinW(v3(s->p_BinW));
        gt.q_BtoW(q4(s->q_BtoW));
        gt.v_BinW(v3(s->v_BinW));
        gt.w_BinB(v3(s->w_BinB));
        gt.a_BinW(v3(s->a_BinW));
        gt_w->write(gt);
      } else if (const auto* i = std::get_if<nr5g::sim::ImuSample>(&*ev)) {
        imu.header().stamp_ns(t);
        imu.f_B(v3(i->f_B));
        imu.w_B(v3(i->w_B));
        imu_w->write(imu);
      } else if (const auto* o = std::get_if<nr5g::sim::OdomSample>(&*ev)) {
        odom.header().stamp_ns(t);
        odom.v_B(v3(o->v_B));
        odom.w_B(v3(o->w_B));
        odom.v_sigma_mps(o->v_sigma_mps);
        odom.w_sigma_radps(o->w_sigma_radps);
        odom_w->write(odom);
      }
      ++published;
      if (end_ns > 0 && t >= end_ns * next_progress / 10) {
        spdlog::info("{:3d} %  t = {:7.1f} s  ({} samples, {:.3f} s behind schedule)", next_progress * 10,
                     nr5g::time::to_sec(t), published, pacer.lag_s(t));
        ++next_progress;
      }
    }
    status.set_state("stopping");
    // Reliable readers get everything before we leave.
    const bool acked = gt_w->flush(5.0) && imu_w->flush(5.0) && odom_w->flush(5.0);
    spdlog::info("published {} samples up to t = {:.2f} s{}", published, nr5g::time::to_sec(last_ns),
                 acked ? "" : " (some readers did not acknowledge everything)");
    return 0;
  });
}
