// EKF predict (one IMU sample) and the fix / odometry updates.
#include <benchmark/benchmark.h>

#include "nr5g/nav/ekf.hpp"

namespace {

using namespace nr5g;
using namespace nr5g::nav;

Ekf make_running() {
  EkfConfig cfg;
  cfg.initial_yaw_rad = 0.0;
  Ekf ekf(cfg);
  nav::ImuSample s;
  s.f_B = Eigen::Vector3d(0.0, 0.0, 9.80665);
  for (int k = 0; k < 30; ++k) {
    s.stamp_ns = k * 5'000'000;
    ekf.process_imu(s);
  }
  PositionFix f;
  f.stamp_ns = s.stamp_ns;
  f.p_inW = Eigen::Vector3d(0, 0, 1);
  f.cov = Eigen::Matrix3d::Identity() * 0.0025;
  ekf.process_fix(f);
  return ekf;
}

void BM_EkfPredict(benchmark::State& state) {
  Ekf ekf = make_running();
  nav::ImuSample s;
  s.stamp_ns = ekf.stamp_ns();
  s.f_B = Eigen::Vector3d(0.1, 0.0, 9.80665);
  s.w_B = Eigen::Vector3d(0.0, 0.0, 0.1);
  for (auto _ : state) {
    s.stamp_ns += 5'000'000;
    ekf.process_imu(s);
  }
}
BENCHMARK(BM_EkfPredict);

void BM_EkfFixUpdate(benchmark::State& state) {
  Ekf ekf = make_running();
  PositionFix f;
  f.p_inW = Eigen::Vector3d(0.01, 0.0, 1.0);
  f.cov = Eigen::Matrix3d::Identity() * 0.0025;
  f.stamp_ns = ekf.stamp_ns();
  for (auto _ : state) {
    f.stamp_ns += 1;  // strictly increasing, within the latency tolerance
    ekf.process_fix(f);
  }
}
BENCHMARK(BM_EkfFixUpdate);

void BM_EkfOdomUpdate(benchmark::State& state) {
  EkfConfig cfg;
  cfg.odom_period_s = 0.0;
  Ekf ekf = make_running();
  nav::OdomSample o;
  o.v_B = Eigen::Vector3d(0.5, 0.0, 0.0);
  o.v_sigma_mps = 0.05;
  o.stamp_ns = ekf.stamp_ns();
  for (auto _ : state) {
    o.stamp_ns += 200'000'000;
    ekf.process_odom(o);
  }
}
BENCHMARK(BM_EkfOdomUpdate);

}  // namespace

BENCHMARK_MAIN();
