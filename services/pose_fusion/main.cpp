// pose_fusion: the UEB's EKF (the paper used robot_localization). Predicts
// with every IMU sample, updates with 5G fixes (their covariance) and wheel
// odometry, and publishes nr5g/ue_pose at IMU rate. Late fixes and odometry
// (a busy machine) are applied at their own stamp (ReplayEkf); a diverged
// state is not published, and the process status says degraded while the
// filter is coasting or diverged.
#include <variant>

#include "nr5g/common/hold_service.hpp"
#include "nr5g/common/log.hpp"
#include "nr5g/common/shutdown.hpp"
#include "nr5g/dds/input_guard.hpp"
#include "nr5g/dds/service.hpp"
#include "nr5g/dds/status.hpp"
#include "nr5g/nav/validate.hpp"
#include "nr5g/nav_msg/admit.hpp"
#include "nr5g/nav_msg/convert.hpp"
#include "nr5g/nav_msg/reasons.hpp"
#include "nr5g/pipeline/run_config.hpp"
#include "nr5g/pose_fusion/pose_fusion_node.hpp"

int main(int argc, char** argv) {
  nr5g::dds::Service service("pose_fusion", "nr5g-sam pose_fusion: EKF of IMU, wheel odometry and 5G fixes (UEB)");
  double hold_s = 0.0;
  service.cli()
      .add_option("--hold", hold_s,
                  "lockstep: hold IMU and odometry until ue_receiver has got there (nr5g/progress), at most this "
                  "much scenario time; 0 = use each sample at once (real time; docs/running.md)")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();

  return service.run(argc, argv, [&](const nr5g::Scenario& scenario) {
    const auto run = nr5g::pipeline::parse_run_config(scenario);  // every section, checked once
    nr5g::dds::Participant participant("pose_fusion", service.args().dds);
    nr5g::dds::StatusPublisher status(participant);
    auto pose_w = participant.batch_writer<nr5g::msg::PoseEstimateBatch>(nr5g::dds::topic::kUePose);
    if (!service.wait_for_readers(participant)) return nr5g::shutdown_requested() ? 0 : 4;
    status.set_state("running");

    nr5g::msg::PoseEstimate out;
    using nr5g::nav::EkfHealth;
    nr5g::pose_fusion::PoseFusionNode::Sink sink;
    // One pose per IMU sample, batched.
    sink.pose = [&](const nr5g::nav::PoseWithCov& s) {
      nr5g::nav_msg::to_msg(s, scenario.robot_id, out);
      pose_w->add(out);
      if (pose_w->pending() + 1 >= nr5g::msg::MAX_BATCH) pose_w->publish();
    };
    // Health changes: logged, and the process state (degraded while
    // coasting or diverged).
    // A state hovering at a threshold (the horizontal sigma at
    // diverged_sigma_m before the heading is known) changes every few
    // epochs: at most one line per 2 s, with the count of those in between
    // (nr5g/status always carries the current state).
    nr5g::log::RateLimiter health_log(std::chrono::milliseconds(2000));
    sink.health = [&](EkfHealth from, EkfHealth h, const std::string& why, nr5g::time::Ns t) {
      uint64_t suppressed = 0;
      if (health_log.allow(suppressed))
        spdlog::info("EKF health {} -> {} at t = {:.3f} s{}{}{}", nr5g::nav::to_string(from), nr5g::nav::to_string(h),
                     nr5g::time::to_sec(t), why.empty() ? "" : ": ", why,
                     suppressed ? fmt::format(" ({} health changes since the last line not logged)", suppressed) : "");
      if (h == EkfHealth::Coasting || h == EkfHealth::Diverged)
        status.set_state("degraded", why);
      else
        status.set_state("running", h == EkfHealth::Initialising ? why : "");
    };
    nr5g::pose_fusion::PoseFusionNode node(run.ekf, sink);
    // Bounded stamps on every input, before the hold (docs/topics.md, "Stamp rules").
    nr5g::dds::InputGuard guard;
    const auto imu_s = guard.stream(nr5g::dds::topic::kImu.name);
    const auto odom_s = guard.stream(nr5g::dds::topic::kWheelOdom.name);
    const auto fix_s = guard.stream(nr5g::dds::topic::kUeFix.name);
    auto fix_r = participant.reader<nr5g::msg::UeFix>(
        nr5g::dds::topic::kUeFix, [&](const nr5g::msg::UeFix& m, const nr5g::dds::ReceiveInfo& info) {
          if (m.robot_id() != scenario.robot_id || !guard.admit(fix_s, m.header().stamp_ns(), info.counters)) return;
          node.fix(nr5g::nav_msg::from_msg(m));
        });
    // IMU and odometry in stamp order through the hold (lockstep: until
    // ue_receiver has got there, so the EKF sees fixes and IMU in stamp order).
    using Clock = std::variant<nr5g::msg::Imu, nr5g::msg::WheelOdom>;
    nr5g::time::HoldQueue<Clock> hold(nr5g::time::from_sec(hold_s));
    hold.set_stall(
        nr5g::time::from_sec(nr5g::time::kHoldStallS));  // ue_receiver gone or starved: as robot_sim's --stall
    auto release = [&] {
      hold.release([&](const Clock& c) {
        if (const auto* i = std::get_if<nr5g::msg::Imu>(&c))
          node.imu(nr5g::nav_msg::from_msg(*i));
        else
          node.odom(nr5g::nav_msg::from_msg(std::get<nr5g::msg::WheelOdom>(c)));
      });
      pose_w->publish();
      // Its poses are written: the lockstep progress (factor_graph, loose,
      // holds its IMU for it; a withheld pose still counts as handled).
      if (const auto f = hold.released_through(); f != INT64_MIN) status.set_scenario_time(f);
    };
    std::unique_ptr<nr5g::dds::Reader<nr5g::msg::Progress>> progress_r;
    if (hold.enabled()) progress_r = nr5g::dds::hold_for(participant, "ue_receiver", hold, release);
    auto odom_r = participant.batch_reader<nr5g::msg::WheelOdomBatch>(
        nr5g::dds::topic::kWheelOdom, [&](const nr5g::msg::WheelOdom& m, const nr5g::dds::ReceiveInfo& info) {
          if (nr5g::nav_msg::admit_motion(guard, odom_s, scenario.robot_id, m, info))
            hold.push(m.header().stamp_ns(), m, 1);  // after IMU of the same stamp
        });
    auto imu_r = participant.batch_reader<nr5g::msg::ImuBatch>(
        nr5g::dds::topic::kImu,
        [&](const nr5g::msg::Imu& m, const nr5g::dds::ReceiveInfo& info) {
          // A sample the filter cannot take does not take a stamp either.
          if (nr5g::nav_msg::admit_motion(guard, imu_s, scenario.robot_id, m, info))
            hold.push(m.header().stamp_ns(), m);
        },
        release);
    // The EKF's own input counters (non-finite, gated, too old, ...) in
    // nr5g/status, by reason, next to the guard's.
    auto* imu_c = &imu_r->counters();
    auto* odom_c = &odom_r->counters();
    auto* fix_c = &fix_r->counters();
    const auto refresh = status.refresh_while([&] {
      std::lock_guard<std::mutex> lock(participant.callback_mutex());
      const auto c = node.counters();
      for (const auto& [r, n] : nr5g::nav_msg::reasons(c, nr5g::nav::Stream::Imu)) imu_c->set_reason(r, n);
      for (const auto& [r, n] : nr5g::nav_msg::reasons(c, nr5g::nav::Stream::Gravity, "gravity_"))
        imu_c->set_reason(r, n);
      for (const auto& [r, n] : nr5g::nav_msg::reasons(c, nr5g::nav::Stream::Odom)) odom_c->set_reason(r, n);
      for (const auto& [r, n] : nr5g::nav_msg::reasons(c, nr5g::nav::Stream::Fix)) fix_c->set_reason(r, n);
    });
    status.ready();  // every reader is up: a lockstep robot_sim may start
    while (!nr5g::wait_for_shutdown(std::chrono::milliseconds(500)))
      nr5g::time::tick_hold(hold, participant.callback_mutex(), "ue_receiver", release);
    imu_r.reset();
    odom_r.reset();
    progress_r.reset();
    {
      std::lock_guard<std::mutex> lock(participant.callback_mutex());
      hold.set_watermark(INT64_MAX);  // end of input: what is held goes in
      release();
      nr5g::time::log_hold_account(hold, "IMU/odometry samples", "ue_receiver");
    }
    fix_r.reset();
    status.set_state("stopping");
    const bool acked = pose_w->flush(5.0);
    const auto& ekf = node.ekf();
    const auto& rs = ekf.replay_stats();
    spdlog::info(
        "published {} poses ({} withheld as diverged); {}; stamps refused: {}; {} replays ({} IMU, {} inputs "
        "re-run); health {}{}",
        node.published(), node.withheld(), node.counters().summary(), guard.summary(), rs.replays, rs.replayed_imu,
        rs.replayed_measurements, nr5g::nav::to_string(ekf.health()),
        acked ? "" : " (some readers did not acknowledge everything)");
    return 0;
  });
}
