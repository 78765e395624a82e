#include "nr5g/robot_sim/wheel_odom_model.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "nr5g/robot_sim/trajectory.hpp"

namespace nr5g::sim {
namespace {

const Trajectory& trajectory() {
  static const Trajectory t{RobotSimConfig{}};
  return t;
}

TEST(WheelOdom, NoiseFreeEqualsBodyVelocityAndRate) {
  WheelOdomConfig cfg;
  cfg.noise = false;
  WheelOdomModel m(cfg, 1);
  const Trajectory& tr = trajectory();
  for (time::Ns t = 0; t <= tr.duration_ns(); t += cfg.period_ns()) {
    const TruthSample s = tr.at(t);
    const OdomSample o = m.measure(s);
    const Eigen::Vector3d v_b = s.q_BtoW.toRotationMatrix().transpose() * s.v_BinW;
    ASSERT_LT((o.v_B - v_b).norm(), 1e-12);
    ASSERT_EQ(o.w_B, s.w_BinB);
    ASSERT_NEAR(o.v_B.y(), 0.0, 1e-12);
    ASSERT_NEAR(o.v_B.z(), 0.0, 1e-12);
    ASSERT_EQ(o.v_sigma_mps, cfg.v_sigma_mps);
    ASSERT_EQ(o.w_sigma_radps, cfg.w_sigma_radps);
  }
}

TEST(WheelOdom, NoisyMeanErrorMatchesSlipModelAndLateralIsZeroMean) {
  const WheelOdomConfig cfg;
  WheelOdomModel m(cfg, 11);
  const Trajectory& tr = trajectory();
  double rel_sum = 0, expected_sum = 0, vy_sum = 0, vy_sq = 0;
  int n = 0;
  for (time::Ns t = 0; t <= tr.duration_ns(); t += cfg.period_ns()) {
    const TruthSample s = tr.at(t);
    const OdomSample o = m.measure(s);
    const Eigen::Vector3d v_b = s.q_BtoW.conjugate() * s.v_BinW;
    if (v_b.x() < 0.5) continue;
    rel_sum += (o.v_B.x() - v_b.x()) / v_b.x();
    expected_sum += cfg.slip_scale_mean - cfg.turn_slip_per_radps * std::abs(s.w_BinB.z());
    vy_sum += o.v_B.y();
    vy_sq += o.v_B.y() * o.v_B.y();
    ++n;
  }
  ASSERT_GT(n, 10000);
  // The OU scale error (sigma 2 %, tau 10 s) averages over ~450 s to within
  // 2 sigma * sqrt(2 tau / T) = 0.6 %.
  EXPECT_NEAR(rel_sum / n, expected_sum / n, 0.008);
  EXPECT_LT(rel_sum / n, 0.0);  // wheels slip: odometry under-reads on average
  const double vy_mean = vy_sum / n;
  EXPECT_LT(std::abs(vy_mean), 4.0 * cfg.v_noise_mps / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(vy_sq / n - vy_mean * vy_mean) / cfg.v_noise_mps, 1.0, 0.05);
}

TEST(WheelOdom, SlipScaleIsSlowOrnsteinUhlenbeck) {
  const WheelOdomConfig cfg;
  WheelOdomModel m(cfg, 5);
  const TruthSample still;
  const int n = 200000;                                                  // 4000 s = 400 correlation times
  const int lag = static_cast<int>(cfg.slip_scale_tau_s * cfg.rate_hz);  // one tau
  std::vector<double> x(n);
  double mean = 0;
  for (int k = 0; k < n; ++k) {
    m.measure(still);
    x[k] = m.slip_scale();
    mean += x[k];
  }
  mean /= n;
  double var = 0, cov = 0;
  for (int k = 0; k < n; ++k) var += (x[k] - mean) * (x[k] - mean);
  for (int k = 0; k + lag < n; ++k) cov += (x[k] - mean) * (x[k + lag] - mean);
  var /= n;
  cov /= (n - lag);
  EXPECT_NEAR(mean, cfg.slip_scale_mean, 0.004);
  EXPECT_NEAR(std::sqrt(var) / cfg.slip_scale_sigma, 1.0, 0.2);
  EXPECT_NEAR(cov / var, std::exp(-1.0), 0.12);  // correlation e^-1 after tau
}

}  // namespace
}  // namespace nr5g::sim
