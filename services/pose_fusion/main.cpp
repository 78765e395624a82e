// pose_fusion: the UEB's EKF (the paper used robot_localization). Predicts
// with every IMU sample, updates with 5G fixes (their covariance) and wheel
// odometry, and publishes nr5g/ue_pose at IMU rate. Late fixes and odometry
// (a busy machine) are applied at their own stamp (ReplayEkf); a diverged
// state is not published, and the process status says degraded while the
// filter is coasting or diverged.
#include "nr5g/common/log.hpp"
#include "nr5g/common/shutdown.hpp"
#include "nr5g/dds/service.hpp"
#include "nr5g/dds/status.hpp"
#include "nr5g/pose_fusion/replay_ekf.hpp"
#include "nr5g/pose_fusion_msg/convert.hpp"

int main(int argc, char** argv) {
  nr5g::dds::Service service("pose_fusion", "nr5g-sam pose_fusion: EKF of IMU, wheel odometry and 5G fixes (UEB)");

  return service.run(argc, argv, [&](const nr5g::Scenario& scenario) {
    auto cfg = nr5g::pose_fusion::parse_ekf_config(scenario.root);
    cfg.p_AinB = scenario.p_AinB;
    nr5g::pose_fusion::ReplayEkf ekf(cfg);

    nr5g::dds::Participant participant("pose_fusion", service.args().dds);
    nr5g::dds::StatusPublisher status(participant);
    auto pose_w = participant.batch_writer<nr5g::msg::PoseEstimateBatch>(nr5g::dds::topic::kUePose);
    if (!service.wait_for_readers(participant)) return nr5g::shutdown_requested() ? 0 : 4;
    status.set_state("running");

    nr5g::msg::PoseEstimate out;
    uint64_t published = 0, withheld = 0;
    using nr5g::pose_fusion::EkfHealth;
    EkfHealth health = EkfHealth::Initialising;
    // Health changes: logged, and the process state (degraded while
    // coasting or diverged). Called from the IMU callback only.
    auto track_health = [&] {
      const EkfHealth h = ekf.health();
      if (h == health) return;
      const std::string why = ekf.health_reason();
      spdlog::info("EKF health {} -> {} at t = {:.3f} s{}{}", nr5g::pose_fusion::to_string(health),
                   nr5g::pose_fusion::to_string(h), nr5g::time::to_sec(ekf.stamp_ns()), why.empty() ? "" : ": ",
                   why);
      health = h;
      if (h == EkfHealth::Coasting || h == EkfHealth::Diverged)
        status.set_state("degraded", why);
      else
        status.set_state("running", h == EkfHealth::Initialising ? why : "");
    };
    auto fix_r = participant.reader<nr5g::msg::UeFix>(
        nr5g::dds::topic::kUeFix, [&](const nr5g::msg::UeFix& m, const nr5g::dds::ReceiveInfo&) {
          if (m.robot_id() == scenario.robot_id) ekf.process_fix(nr5g::pose_fusion_msg::from_msg(m));
        });
    auto odom_r = participant.batch_reader<nr5g::msg::WheelOdomBatch>(
        nr5g::dds::topic::kWheelOdom, [&](const nr5g::msg::WheelOdom& m, const nr5g::dds::ReceiveInfo&) {
          if (m.robot_id() == scenario.robot_id) ekf.process_odom(nr5g::pose_fusion_msg::from_msg(m));
        });
    // One pose per IMU sample, published as one message per IMU message.
    auto imu_r = participant.batch_reader<nr5g::msg::ImuBatch>(
        nr5g::dds::topic::kImu,
        [&](const nr5g::msg::Imu& m, const nr5g::dds::ReceiveInfo&) {
          if (m.robot_id() != scenario.robot_id) return;
          ekf.process_imu(nr5g::pose_fusion_msg::from_msg(m));
          track_health();
          const auto s = ekf.state();
          status.set_scenario_time(m.header().stamp_ns());
          if (!s.valid) {  // initialising, or diverged: not published
            if (ekf.initialised()) ++withheld;
            return;
          }
          nr5g::pose_fusion_msg::to_msg(s, scenario.robot_id, out);
          pose_w->add(out);
          ++published;
        },
        [&] { pose_w->publish(); });
    while (!nr5g::wait_for_shutdown(std::chrono::milliseconds(500))) {
    }
    imu_r.reset();
    odom_r.reset();
    fix_r.reset();
    status.set_state("stopping");
    const bool acked = pose_w->flush(5.0);
    const auto& rs = ekf.replay_stats();
    spdlog::info("published {} poses ({} withheld as diverged); {}; {} replays ({} IMU, {} inputs re-run); "
                 "health {}{}",
                 published, withheld, ekf.counters().summary(), rs.replays, rs.replayed_imu,
                 rs.replayed_measurements, nr5g::pose_fusion::to_string(ekf.health()),
                 acked ? "" : " (some readers did not acknowledge everything)");
    return 0;
  });
}
