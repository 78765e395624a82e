// factor_graph benchmarks on synthetic paper-like data (5 gNBs, 25 Hz ranges,
// sigma 5 cm, robot_sim IMU/odometry): keyframe update time (median, p99)
// against the window size, and the per-IMU-sample output path.
#include <algorithm>
#include <vector>

#include <benchmark/benchmark.h>

#include "nr5g/factor_graph/smoother.hpp"
#include "synthetic.hpp"

namespace {

using namespace nr5g;

void BM_KeyframeUpdate(benchmark::State& state) {
  std::vector<double> ms;
  for (auto _ : state) {
    factor_graph::SmootherConfig cfg;
    cfg.window_size = static_cast<int>(state.range(0));
    factor_graph::FixedLagSmoother fg(cfg);
    test::SynthOptions o;
    o.duration_s = 40.0;
    test::SynthSink sink;
    sink.imu = [&](const nav::ImuSample& i) { fg.add_imu(i); };
    sink.odom = [&](const nav::OdomSample& d) { fg.add_odom(d); };
    sink.ranges = [&](const nav::RangeEpoch& e, const Eigen::Vector3d&) {
      const uint64_t before = fg.last_update().keyframes;
      fg.add_range_epoch(e);
      if (fg.last_update().keyframes != before && fg.window_size() >= static_cast<std::size_t>(cfg.window_size))
        ms.push_back(fg.last_update().total_ms);
    };
    test::run_synthetic(o, sink);
  }
  std::sort(ms.begin(), ms.end());
  if (!ms.empty()) {
    state.counters["median_ms"] = ms[ms.size() / 2];
    state.counters["p99_ms"] = ms[std::min(ms.size() - 1, ms.size() * 99 / 100)];
    state.counters["keyframes"] = static_cast<double>(ms.size());
  }
}
BENCHMARK(BM_KeyframeUpdate)->Arg(5)->Arg(10)->Arg(15)->Arg(20)->Arg(30)->Unit(benchmark::kSecond)->Iterations(1);

void BM_OutputPathPerImuSample(benchmark::State& state) {
  // Initialise on 15 s of data, then time add_imu alone between radio epochs.
  factor_graph::FixedLagSmoother fg(factor_graph::SmootherConfig{});
  std::vector<nav::ImuSample> imu;
  test::SynthOptions o;
  o.duration_s = 16.0;
  test::SynthSink sink;
  sink.imu = [&](const nav::ImuSample& i) {
    if (i.stamp_ns < 15'000'000'000)
      fg.add_imu(i);
    else
      imu.push_back(i);
  };
  sink.odom = [&](const nav::OdomSample& d) {
    if (d.stamp_ns < 15'000'000'000) fg.add_odom(d);
  };
  sink.ranges = [&](const nav::RangeEpoch& e, const Eigen::Vector3d&) {
    if (e.stamp_ns < 15'000'000'000) fg.add_range_epoch(e);
  };
  test::run_synthetic(o, sink);
  std::size_t k = 0;
  for (auto _ : state) {
    if (k == imu.size()) {
      state.PauseTiming();
      k = 0;
      // restart the stream: stamps must increase, so shift them
      for (auto& s : imu) s.stamp_ns += 1'000'000'000;
      state.ResumeTiming();
    }
    fg.add_imu(imu[k++]);
    benchmark::DoNotOptimize(fg.latest());
  }
}
BENCHMARK(BM_OutputPathPerImuSample)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
