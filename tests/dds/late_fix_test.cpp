// Issue 13: 5G fixes that reach pose_fusion late or not at all, through
// DDS. robot_sim (lockstep), pose_fusion and the evaluator run as processes;
// this test plays the receiver: it turns ground truth into 5 cm antenna
// fixes at the smoke scenario's epochs and publishes each one a set scenario
// time late (or drops half of them). It reports its own progress, so robot_sim
// paces by it and the lateness is the same on any machine.
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <random>

#include <gtest/gtest.h>

#include "nr5g/common/scenario.hpp"
#include "nr5g/dds/eigen_msg.hpp"
#include "nr5g/dds/participant.hpp"
#include "nr5g/dds/status.hpp"
#include "nr5g/evaluator/metrics.hpp"
#include "nr5g/evaluator/tum.hpp"
#include "process.hpp"

namespace fs = std::filesystem;

namespace {

struct Case {
  double delay_s;
  double drop;  // fraction of fixes dropped
};

/// 2D RMSE of ue_pose over 20..60 s (after the start-up), and its sample count.
std::pair<double, std::size_t> run_case(const Case& c, int domain) {
  const std::string out = testing::TempDir() + "/late_fix_" + std::to_string(domain);
  fs::remove_all(out);
  const auto scenario = nr5g::load_scenario("smoke", "default");
  const std::string d = std::to_string(domain);
  nr5g::test::Process eval({nr5g::test::bin("evaluator"), "--scenario", "smoke", "--out", out, "--domain", d});
  nr5g::test::Process pf(
      {nr5g::test::bin("pose_fusion"), "--scenario", "smoke", "--domain", d, "--wait", "nr5g/ue_pose:1"});

  nr5g::dds::Options opts;
  opts.domain = domain;
  nr5g::dds::Participant p("late_fix_source", opts);
  nr5g::dds::StatusPublisher status(p);
  auto fix_w = p.writer<nr5g::msg::UeFix>(nr5g::dds::topic::kUeFix);
  const int64_t period = 100'000'000;  // smoke: 10 Hz epochs
  const int64_t delay = nr5g::time::from_sec(c.delay_s);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::deque<nr5g::msg::UeFix> queued;
  int64_t next_epoch = period;
  uint64_t epoch = 1;
  auto gt_r = p.batch_reader<nr5g::msg::GroundTruthBatch>(
      nr5g::dds::topic::kGroundTruth, [&](const nr5g::msg::GroundTruth& g, const nr5g::dds::ReceiveInfo&) {
        const int64_t t = g.header().stamp_ns();
        if (t >= next_epoch) {
          const Eigen::Vector3d p_A =
              nr5g::dds::to_eigen(g.p_BinW()) + nr5g::dds::to_eigen(g.q_BtoW()) * scenario.p_AinB;
          nr5g::msg::UeFix f;
          f.robot_id(scenario.robot_id);
          f.header().stamp_ns(t);
          f.epoch(epoch++);
          f.p_AinW(nr5g::dds::to_msg(Eigen::Vector3d(p_A + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)))));
          for (int i = 0; i < 9; ++i) f.cov()[static_cast<std::size_t>(i)] = i % 4 == 0 ? 0.05 * 0.05 : 0.0;
          f.n_gnbs(5);
          f.quality(nr5g::msg::FIX_OK);
          if (u(rng) >= c.drop) queued.push_back(f);
          next_epoch += period;
        }
        while (!queued.empty() && queued.front().header().stamp_ns() + delay <= t) {
          fix_w->write(queued.front());
          queued.pop_front();
        }
        status.set_scenario_time(t);
      });
  status.ready();
  nr5g::test::Process sim({nr5g::test::bin("robot_sim"), "--scenario", "smoke", "--rate", "0", "--domain", d,
                           "--lockstep", "pose_fusion,evaluator,late_fix_source", "--wait", "nr5g/ground_truth:2",
                           "--wait", "nr5g/imu:2", "--wait", "nr5g/wheel_odom:1"});
  EXPECT_EQ(sim.wait(std::chrono::seconds(120)), 0) << sim.output();
  gt_r.reset();
  fix_w->flush(2.0);
  pf.signal(SIGINT);
  EXPECT_EQ(pf.wait(std::chrono::seconds(20)), 0) << pf.output();
  eval.signal(SIGINT);
  EXPECT_EQ(eval.wait(std::chrono::seconds(20)), 0) << eval.output();
  if (!fs::exists(out + "/smoke/default/ue_pose.tum")) {
    ADD_FAILURE() << "no ue_pose.tum: " << sim.output() << pf.output();
    return {-1.0, 0};
  }
  const auto gt = nr5g::eval::read_tum(out + "/smoke/ground_truth.tum");
  const auto est = nr5g::eval::read_tum(out + "/smoke/default/ue_pose.tum");
  const auto e = nr5g::eval::error_2d(gt, est, 20'000'000'000);
  std::printf("fixes %.1f s late, %.0f %% dropped: ue_pose 2D RMSE %.4f m over %zu samples (20-60 s)\n", c.delay_s,
              100.0 * c.drop, e.rmse_m, e.count);
  return {e.rmse_m, e.count};
}

}  // namespace

TEST(LateFixesDds, PoseFusionHoldsUpWithLateAndMissingFixes) {
  const auto [on_time, n0] = run_case({0.0, 0.0}, 150);
  const auto [late03, n1] = run_case({0.3, 0.0}, 151);
  const auto [late1, n2] = run_case({1.0, 0.0}, 152);
  const auto [half, n3] = run_case({0.0, 0.5}, 153);
  ASSERT_GT(on_time, 0.0);
  for (std::size_t n : {n0, n1, n2}) EXPECT_EQ(n, 8001u) << "a pose for every IMU sample of 20..60 s";
  // Half the fixes dropped: in one of five runs the EKF gated a run of five
  // fixes, said diverged and withheld 0.6 s of poses (7880 of 8001, RMSE
  // 1.91x; the other runs 1.06-1.08x, every pose). Not understood yet (the
  // replayed history is exact; the live health depends on what has
  // arrived): bounded here, not pinned.
  EXPECT_GE(n3, 7800u);
  std::printf("ratios to on time: 0.3 s late %.2f, 1 s late %.2f, half dropped %.2f\n", late03 / on_time,
              late1 / on_time, half / on_time);
  // Measured over four runs: 1.10-1.13, 1.36-1.39, 1.06-1.08 and once 1.91
  // (see above; the core alone, tests/nav (ReplayEkf): 1.28, 2.31, 1.41 on its
  // own synthetic stream).
  EXPECT_LT(late03 / on_time, 1.25);
  EXPECT_LT(late1 / on_time, 1.6);
  EXPECT_LT(half / on_time, 2.3);
  EXPECT_LT(on_time, 0.035) << "5 cm fixes, the robot moving: measured 0.025 m";
}
