// Preintegration against the exact robot_sim trajectory (noise-free IMU),
// its bias Jacobians against re-integration.
#include <gtest/gtest.h>

#include "nr5g/factor_graph/preintegration.hpp"
#include "nr5g/nav/so3.hpp"
#include "nr5g/robot_sim/imu_model.hpp"
#include "nr5g/robot_sim/trajectory.hpp"

namespace nr5g {
namespace {

using factor_graph::Preintegration;
namespace so3 = nav::so3;
const Eigen::Vector3d kZ = Eigen::Vector3d::Zero();

Preintegration integrate_truth(const sim::Trajectory& traj, time::Ns t0, time::Ns t1, time::Ns step,
                               const Eigen::Vector3d& bg, const Eigen::Vector3d& ba, const Eigen::Vector3d& true_bg,
                               const Eigen::Vector3d& true_ba) {
  Preintegration pre(nav::ImuNoise{}, bg, ba);
  nav::ImuSample prev = sim::ideal_imu(traj.at(t0));
  for (time::Ns t = t0 + step; t <= t1; t += step) {
    const nav::ImuSample s = sim::ideal_imu(traj.at(t));
    pre.integrate(time::to_sec(step), prev.f_B + true_ba, prev.w_B + true_bg, s.f_B + true_ba, s.w_B + true_bg);
    prev = s;
  }
  return pre;
}

nav::NavState nav(const sim::TruthSample& t) {
  nav::NavState x;
  x.R_BtoW = t.q_BtoW.toRotationMatrix();
  x.p_BinW = t.p_BinW;
  x.v_BinW = t.v_BinW;
  return x;
}

TEST(Preintegration, MatchesGroundTruthOnNoiseFreeImu) {
  sim::RobotSimConfig cfg;
  cfg.imu.noise = false;
  const sim::Trajectory traj(cfg);
  double worst_p = 0.0, worst_v = 0.0, worst_r = 0.0;
  // 1 s intervals (25 keyframes' worth) all along the run, 200 Hz samples
  for (double t = 4.0; t < 480.0; t += 13.7) {
    const time::Ns t0 = time::from_sec(t), t1 = t0 + time::kNsPerSec;
    const Preintegration pre = integrate_truth(traj, t0, t1, 5'000'000, kZ, kZ, kZ, kZ);
    const auto xj = pre.predict(nav(traj.at(t0)));
    const sim::TruthSample truth = traj.at(t1);
    worst_p = std::max(worst_p, (xj.p_BinW - truth.p_BinW).norm());
    worst_v = std::max(worst_v, (xj.v_BinW - truth.v_BinW).norm());
    worst_r = std::max(worst_r, so3::log_R(xj.R_BtoW.transpose() * truth.q_BtoW.toRotationMatrix()).norm());
  }
  RecordProperty("worst_p_m", std::to_string(worst_p));
  EXPECT_LT(worst_p, 1e-4);
  EXPECT_LT(worst_v, 2e-4);
  EXPECT_LT(worst_r, 1e-5);
}

TEST(Preintegration, BiasJacobiansMatchReintegration) {
  sim::RobotSimConfig cfg;
  cfg.imu.noise = false;
  const sim::Trajectory traj(cfg);
  const time::Ns t0 = time::from_sec(60.0), t1 = t0 + time::kNsPerSec;
  const Eigen::Vector3d bg(0.002, -0.001, 0.003), ba(0.02, -0.03, 0.01);
  // samples carry the bias; linearised at zero bias, corrected to (bg, ba)
  const Preintegration lin = integrate_truth(traj, t0, t1, 5'000'000, kZ, kZ, bg, ba);
  const Preintegration exact = integrate_truth(traj, t0, t1, 5'000'000, bg, ba, bg, ba);
  const Eigen::Matrix3d dR_first = lin.dR_corrected(bg);
  const double e_r = so3::log_R(dR_first.transpose() * exact.dR()).norm();
  const double e_v = (lin.dv_corrected(bg, ba) - exact.dv()).norm();
  const double e_p = (lin.dp_corrected(bg, ba) - exact.dp()).norm();
  // without correction the errors are ~ |b| T: the first order removes almost all
  const double raw_v = (lin.dv() - exact.dv()).norm();
  EXPECT_LT(e_r, 1e-6);
  EXPECT_LT(e_v, 0.01 * raw_v);
  EXPECT_LT(e_p, 1e-4);
}

TEST(Preintegration, CovarianceMatchesMonteCarlo) {
  // Zero-mean white noise on a constant reading: the preintegrated position
  // and velocity spread must match the propagated covariance within 15 %.
  nav::ImuNoise n;
  n.accelerometer_noise_density = 0.01;
  n.gyroscope_noise_density = 1e-3;
  const double dt = 0.005, sa = n.accelerometer_noise_density / std::sqrt(dt),
               sg = n.gyroscope_noise_density / std::sqrt(dt);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  const int runs = 400, steps = 200;
  Eigen::Matrix<double, 9, 9> S = Eigen::Matrix<double, 9, 9>::Zero();
  Preintegration ref(n, kZ, kZ);
  const Eigen::Vector3d f(0.0, 0.0, 9.81), w(0.0, 0.0, 0.2);
  for (int k = 0; k < steps; ++k) ref.integrate(dt, f, w, f, w);
  for (int r = 0; r < runs; ++r) {
    Preintegration pre(n, kZ, kZ);
    // one noise draw per interval (held over it): the discrete model of the propagation
    for (int k = 0; k < steps; ++k) {
      const Eigen::Vector3d na(sa * g(rng), sa * g(rng), sa * g(rng));
      const Eigen::Vector3d ng(sg * g(rng), sg * g(rng), sg * g(rng));
      pre.integrate(dt, f + na, w + ng, f + na, w + ng);
    }
    Eigen::Matrix<double, 9, 1> e;
    e.segment<3>(0) = so3::log_R(ref.dR().transpose() * pre.dR());
    e.segment<3>(3) = pre.dp() - ref.dp();
    e.segment<3>(6) = pre.dv() - ref.dv();
    S += e * e.transpose() / runs;
  }
  const Eigen::Matrix<double, 9, 9> P = ref.covariance().topLeftCorner<9, 9>();
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(S(i, i) / P(i, i), 1.0, 0.2) << "component " << i;
}

}  // namespace
}  // namespace nr5g
