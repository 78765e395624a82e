#include "nr5g/robot_sim/imu_model.hpp"

#include <cmath>
#include <functional>
#include <vector>

#include <gtest/gtest.h>

#include "nr5g/robot_sim/sim_source.hpp"
#include "nr5g/robot_sim/trajectory.hpp"
#include "test_util.hpp"

namespace nr5g::sim {
namespace {

// Dead reckoning from the truth state at t0 with the noise-free IMU at its
// 200 Hz stamps: rotation by the 4th-order Magnus step for a linearly varying
// rate, Exp(h (w0 + w1) / 2 + h^2 / 12 w0 x w1); velocity by the trapezoid
// rule on a_W = R f + g; position exact for linear a_W. Any error in the
// truth/IMU pair (sign, frame, gravity) shows up as metres, not millimetres.
struct Errors {
  double position_m;
  double angle_rad;
};

enum class Fault { kNone, kNoGravity, kGyroSign, kForceInWorld, kTransposedRotation };

Errors dead_reckon(const Trajectory& tr, time::Ns t0, double window_s, Fault fault) {
  const ImuConfig imu_cfg;
  const time::Ns dt_ns = imu_cfg.period_ns();
  const double h = time::to_sec(dt_ns);
  const TruthSample start = tr.at(t0);
  Eigen::Matrix3d r = start.q_BtoW.toRotationMatrix();
  Eigen::Vector3d v = start.v_BinW, p = start.p_BinW;
  const Eigen::Vector3d g = fault == Fault::kNoGravity ? Eigen::Vector3d::Zero() : gravity_W();
  auto accel_w = [&](const Eigen::Matrix3d& rot, const Eigen::Vector3d& f) -> Eigen::Vector3d {
    if (fault == Fault::kForceInWorld) return f + g;
    if (fault == Fault::kTransposedRotation) return rot.transpose() * f + g;
    return rot * f + g;
  };
  ImuSample m0 = ideal_imu(start);
  if (fault == Fault::kGyroSign) m0.w_B = -m0.w_B;
  const auto steps = static_cast<int>(std::llround(window_s / h));
  for (int k = 0; k < steps; ++k) {
    ImuSample m1 = ideal_imu(tr.at(t0 + (k + 1) * dt_ns));
    if (fault == Fault::kGyroSign) m1.w_B = -m1.w_B;
    const Eigen::Vector3d a0 = accel_w(r, m0.f_B);
    const Eigen::Matrix3d r1 = r * test::exp_so3(0.5 * h * (m0.w_B + m1.w_B) + h * h / 12.0 * m0.w_B.cross(m1.w_B));
    const Eigen::Vector3d a1 = accel_w(r1, m1.f_B);
    p += v * h + h * h * (a0 / 3.0 + a1 / 6.0);
    v += 0.5 * h * (a0 + a1);
    r = r1;
    m0 = m1;
  }
  const TruthSample end = tr.at(t0 + steps * dt_ns);
  return {(p - end.p_BinW).norm(), test::angle_between(Eigen::Quaterniond(r), end.q_BtoW)};
}

const Trajectory& trajectory() {
  static const Trajectory t{RobotSimConfig{}};
  return t;
}

// Stated tolerances (docs/robot_sim.md): 30 s windows at 200 Hz.
constexpr double kWindowS = 30.0;
constexpr double kPositionTolM = 1e-3;
constexpr double kAngleTolRad = 2e-6;

std::vector<time::Ns> window_starts(const Trajectory& tr) {
  std::vector<time::Ns> out;
  for (double t0 = 0.0; t0 + kWindowS <= time::to_sec(tr.duration_ns()); t0 += 55.0) out.push_back(time::from_sec(t0));
  return out;
}

TEST(Imu, NoiseFreeIntegrationReproducesGroundTruth) {
  const Trajectory& tr = trajectory();
  double worst_p = 0, worst_a = 0;
  for (time::Ns t0 : window_starts(tr)) {
    const Errors e = dead_reckon(tr, t0, kWindowS, Fault::kNone);
    EXPECT_LT(e.position_m, kPositionTolM) << "window at " << time::to_sec(t0) << " s";
    EXPECT_LT(e.angle_rad, kAngleTolRad) << "window at " << time::to_sec(t0) << " s";
    worst_p = std::max(worst_p, e.position_m);
    worst_a = std::max(worst_a, e.angle_rad);
  }
  std::printf("[ info ] %zu windows of %.0f s: worst position %.3g m, angle %.3g rad\n", window_starts(tr).size(),
              kWindowS, worst_p, worst_a);
}

TEST(Imu, IntegrationCheckDetectsSignFrameAndGravityErrors) {
  // The same check fails by a wide margin on each classic mistake.
  const Trajectory& tr = trajectory();
  const time::Ns t0 = time::from_sec(60.0);
  for (Fault f : {Fault::kNoGravity, Fault::kGyroSign, Fault::kForceInWorld, Fault::kTransposedRotation}) {
    const Errors e = dead_reckon(tr, t0, kWindowS, f);
    EXPECT_GT(e.position_m, 100 * kPositionTolM) << "fault " << static_cast<int>(f);
  }
  EXPECT_GT(dead_reckon(tr, t0, kWindowS, Fault::kGyroSign).angle_rad, 100 * kAngleTolRad);
}

TEST(Imu, NoiseOffGivesExactTruthValues) {
  ImuConfig cfg;
  cfg.noise = false;
  ImuModel m(cfg, 7);
  const TruthSample s = trajectory().at(time::from_sec(100.0));
  const ImuSample a = m.measure(s), b = ideal_imu(s);
  EXPECT_EQ(a.f_B, b.f_B);
  EXPECT_EQ(a.w_B, b.w_B);
  // At rest on flat ground the accelerometer reads +g up.
  const ImuSample rest = ideal_imu(TruthSample{});
  EXPECT_NEAR(rest.f_B.z(), 9.80665, 1e-12);
}

TEST(Imu, WhiteNoiseStdMatchesConfiguredDiscreteSigma) {
  ImuConfig cfg;  // defaults, random walk and initial bias included
  ImuModel m(cfg, 42);
  const TruthSample truth = trajectory().at(time::from_sec(100.0));
  const ImuSample ideal = ideal_imu(truth);
  // Differences of consecutive errors remove the (slow) bias:
  // var = 2 sigma_d^2 + sigma_rw^2.
  const int n = 50000;
  Eigen::Array3d sa = Eigen::Array3d::Zero(), sg = Eigen::Array3d::Zero();
  const ImuSample first = m.measure(truth);
  Eigen::Vector3d pa = first.f_B - ideal.f_B, pg = first.w_B - ideal.w_B;
  for (int k = 0; k < n; ++k) {
    const ImuSample s = m.measure(truth);
    const Eigen::Vector3d ea = s.f_B - ideal.f_B, eg = s.w_B - ideal.w_B;
    sa += (ea - pa).array().square();
    sg += (eg - pg).array().square();
    pa = ea;
    pg = eg;
  }
  const Eigen::Array3d std_a = (sa / (2.0 * n)).sqrt(), std_g = (sg / (2.0 * n)).sqrt();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(std_a[i] / cfg.accel_sigma_discrete(), 1.0, 0.03) << "axis " << i;
    EXPECT_NEAR(std_g[i] / cfg.gyro_sigma_discrete(), 1.0, 0.03) << "axis " << i;
  }
  // sigma_d = density * sqrt(rate): 1e-3 * sqrt(200) = 0.01414 m/s^2.
  EXPECT_NEAR(cfg.accel_sigma_discrete(), 0.0141421356, 1e-9);
}

TEST(Imu, WhiteNoiseAloneHasZeroMeanAndConfiguredStd) {
  ImuConfig cfg;
  cfg.accelerometer_random_walk = cfg.gyroscope_random_walk = 0.0;
  cfg.accelerometer_bias_sigma0 = cfg.gyroscope_bias_sigma0 = 0.0;
  ImuModel m(cfg, 3);
  const TruthSample truth;
  const ImuSample ideal = ideal_imu(truth);
  const int n = 40000;
  Eigen::Array3d mean = Eigen::Array3d::Zero(), sq = Eigen::Array3d::Zero();
  for (int k = 0; k < n; ++k) {
    const Eigen::Array3d e = (m.measure(truth).f_B - ideal.f_B).array();
    mean += e;
    sq += e.square();
  }
  mean /= n;
  const Eigen::Array3d sd = (sq / n - mean.square()).sqrt();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(sd[i] / cfg.accel_sigma_discrete(), 1.0, 0.03);
    EXPECT_LT(std::abs(mean[i]), 4.0 * cfg.accel_sigma_discrete() / std::sqrt(n));
  }
}

TEST(Imu, BiasRandomWalkVarianceGrowsLinearlyWithTime) {
  ImuConfig cfg;
  cfg.accelerometer_bias_sigma0 = cfg.gyroscope_bias_sigma0 = 0.0;
  const int runs = 300, n1 = 1000, n2 = 4000;
  double va1 = 0, va2 = 0, vg2 = 0;
  const TruthSample truth;
  for (int r = 0; r < runs; ++r) {
    ImuModel m(cfg, stream_seed(static_cast<uint64_t>(r), Stream::kImu));
    for (int k = 0; k < n2; ++k) {
      m.measure(truth);
      if (k + 1 == n1) va1 += m.accel_bias().squaredNorm();
    }
    va2 += m.accel_bias().squaredNorm();
    vg2 += m.gyro_bias().squaredNorm();
  }
  // Per axis: var(n) = n sigma_rw_d^2, sigma_rw_d = rw / sqrt(rate).
  va1 /= 3.0 * runs;
  va2 /= 3.0 * runs;
  vg2 /= 3.0 * runs;
  const double sa = cfg.accel_rw_sigma_discrete(), sg = cfg.gyro_rw_sigma_discrete();
  EXPECT_NEAR(va1 / (n1 * sa * sa), 1.0, 0.2);
  EXPECT_NEAR(va2 / (n2 * sa * sa), 1.0, 0.2);
  EXPECT_NEAR(vg2 / (n2 * sg * sg), 1.0, 0.2);
}

TEST(Imu, InitialBiasesFollowStatedSigma) {
  const ImuConfig cfg;
  const int runs = 1000;
  double va = 0, vg = 0;
  for (int r = 0; r < runs; ++r) {
    const ImuModel m(cfg, stream_seed(static_cast<uint64_t>(r), Stream::kImu));
    va += m.accel_bias().squaredNorm();
    vg += m.gyro_bias().squaredNorm();
  }
  EXPECT_NEAR(std::sqrt(va / (3.0 * runs)) / cfg.accelerometer_bias_sigma0, 1.0, 0.1);
  EXPECT_NEAR(std::sqrt(vg / (3.0 * runs)) / cfg.gyroscope_bias_sigma0, 1.0, 0.1);
}

}  // namespace
}  // namespace nr5g::sim
