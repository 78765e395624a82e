// ue_receiver_bench: timing and accuracy figures for docs/radio.md (not a test).
//   ToaFixEpoch/<scenario>      ToA (with the NLoS evidence and score) for the 5 gNBs + the fix, per epoch
//   Multilateration/<solver>    LS vs GA on Gaussian ranges (σ 0.5 m) at the paper geometry
//   StraightLine/<scenario>/<profile>  2D fix RMSE over a 60 s straight line through
//                               the origin (and the barn), beside the mean HEB (the bound)
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <string>

#include "nr5g/common/scenario.hpp"
#include "nr5g/gnb_emulator/gnb_emulator.hpp"
#include "nr5g/ue_receiver/ue_receiver.hpp"

using namespace nr5g;

namespace {

struct Scenario {
  radio::RadioConfig radio;
  std::vector<radio::CellConfig> cells;
  gnb_emulator::ChannelConfig channel;
  ue_receiver::UeReceiverConfig rx;
};

// `paper`: the scenario's paper overlay (whole-sample ToA, GA multilateration).
Scenario load(const std::string& name, bool paper) {
  const config::Node root = load_scenario(name, paper ? "paper" : "default").root;
  Scenario s;
  s.radio = radio::parse_radio(root);
  s.cells = radio::parse_cells(root, s.radio);
  s.channel = gnb_emulator::parse_channel(root);
  s.rx = ue_receiver::parse_ue_receiver(root);
  return s;
}

void toa_fix_epoch(benchmark::State& state, const std::string& name, bool paper) {
  const Scenario s = load(name, paper);
  gnb_emulator::GnbEmulator emu(s.radio, s.cells, s.channel);
  ue_receiver::UeReceiver rx(s.radio, s.cells, s.rx);
  std::vector<radio::PrsObservation> obs = emu.epoch(0, 0, {3.0, -2.0, 1.0});
  int64_t t = 0;
  for (auto _ : state) {
    t += emu.epoch_period_ns();
    for (auto& o : obs) o.stamp_ns += emu.epoch_period_ns();
    const ue_receiver::FixResult f = rx.process_epoch(obs, t + 2'000'000, t);
    benchmark::DoNotOptimize(f.fix.p_UinW);
    if (f.reason != ue_receiver::RejectReason::None) state.SkipWithError("no fix");
  }
}

void multilateration(benchmark::State& state, bool genetic) {
  const std::vector<Eigen::Vector3d> g = {
      {800, -800, 25}, {-800, -800, 25}, {1000, 0, 25}, {-700, 700, 25}, {300, 900, 25}};
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n01(0.0, 1.0);
  const Eigen::Vector3d truth(12, -7, 1);
  ue_receiver::LeastSquaresConfig ls;
  ls.z_prior_sigma_m = 0.5;
  ue_receiver::GeneticConfig ga;
  double se = 0;
  int64_t n = 0;
  for (auto _ : state) {
    state.PauseTiming();
    std::vector<ue_receiver::RangeMeasurement> r;
    for (std::size_t i = 0; i < g.size(); ++i)
      r.push_back({static_cast<uint32_t>(i + 1), g[i], (truth - g[i]).norm() + 0.5 * n01(rng), 0.5});
    state.ResumeTiming();
    const ue_receiver::MlatSolution f = genetic ? ue_receiver::solve_genetic(r, ga, {0, 0, 1}, rng)
                                                : ue_receiver::solve_least_squares(r, ls, {0, 0, 1}, 1.0);
    se += (f.p_UinW - truth).head<2>().squaredNorm();
    ++n;
  }
  state.counters["rmse_2d_m"] = std::sqrt(se / static_cast<double>(n));
}

void straight_line(benchmark::State& state, const std::string& name, bool paper) {
  for (auto _ : state) {
    const Scenario s = load(name, paper);
    gnb_emulator::GnbEmulator emu(s.radio, s.cells, s.channel);
    ue_receiver::UeReceiver rx(s.radio, s.cells, s.rx);
    const double duration_s = 60.0;
    const int64_t period = emu.epoch_period_ns();
    const int64_t n_epochs = static_cast<int64_t>(duration_s * 1e9) / period;
    double se = 0, heb2 = 0;
    int64_t fixes = 0;
    for (int64_t k = 0; k < n_epochs; ++k) {
      const int64_t t = k * period;
      const double u = static_cast<double>(t) * 1e-9 / duration_s;       // 0..1
      const Eigen::Vector3d p(-27.0 + 54.0 * u, -12.0 + 24.0 * u, 1.0);  // ~1 m/s, via the barn
      const ue_receiver::FixResult f = rx.process_epoch(emu.epoch(k, t, p), t + 2'000'000, t);
      if (f.reason != ue_receiver::RejectReason::None) continue;
      se += (f.fix.p_UinW - p).head<2>().squaredNorm();
      heb2 += f.bound.heb_m * f.bound.heb_m;
      ++fixes;
    }
    state.counters["rmse_2d_m"] = std::sqrt(se / static_cast<double>(std::max<int64_t>(fixes, 1)));
    state.counters["heb_m"] = std::sqrt(heb2 / static_cast<double>(std::max<int64_t>(fixes, 1)));
    state.counters["fix_rate"] = static_cast<double>(fixes) / static_cast<double>(n_epochs);
  }
}

}  // namespace

int main(int argc, char** argv) {
  for (const char* sc : {"paper_fr1", "paper_fr2", "field_fr1", "field_fr2", "rma_fr1", "rma_fr2"}) {
    benchmark::RegisterBenchmark((std::string("ToaFixEpoch/") + sc + "/default").c_str(), [sc](benchmark::State& st) {
      toa_fix_epoch(st, sc, false);
    })->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark((std::string("ToaFixEpoch/") + sc + "/paper").c_str(), [sc](benchmark::State& st) {
      toa_fix_epoch(st, sc, true);
    })->Unit(benchmark::kMicrosecond);
  }
  benchmark::RegisterBenchmark("Multilateration/least_squares", [](benchmark::State& st) {
    multilateration(st, false);
  })->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("Multilateration/genetic", [](benchmark::State& st) {
    multilateration(st, true);
  })->Unit(benchmark::kMicrosecond);
  for (const char* sc : {"paper_fr1", "paper_fr2", "field_fr1", "field_fr2"})
    for (const bool paper : {false, true})
      benchmark::RegisterBenchmark((std::string("StraightLine/") + sc + (paper ? "/paper" : "/default")).c_str(),
                                   [sc, paper](benchmark::State& st) { straight_line(st, sc, paper); })
          ->Iterations(1)
          ->Unit(benchmark::kMillisecond);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
