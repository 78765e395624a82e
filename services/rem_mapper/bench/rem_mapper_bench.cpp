// rem_mapper_bench: timing figures for docs/rem_mapper.md (not a test).
// The paper_fr1 scenario's radio and auto area (the gNBs ~1 km out, 5 m
// cells), a map learnt along a 5-row lawnmower path over the field.
//   Solve/default, Solve/ga     one RSSI solve (5 gNBs) on the learnt map
//   Add                         one measurement into the map (no refresh)
//   Epoch/<interp>              RemMapper::add_epoch (solve + 5 measurements), default profile
//   TileEncode/<interp>         one 64 x 64 tile view of a changed tile (refresh + copy)
//   Save                        the whole map to disk (atomic)
#include <benchmark/benchmark.h>

#include <cstdio>
#include <random>
#include <string>

#include "nr5g/common/scenario.hpp"
#include "nr5g/rem_mapper/rem_mapper.hpp"

using namespace nr5g;
using namespace nr5g::rem_mapper;

namespace {

struct Scene {
  RemConfig cfg;
  radio::RadioConfig radio;
  std::vector<radio::CellConfig> cells;
};

Scene load(Interpolator interp) {
  const config::Node root = load_scenario("paper_fr1", "default").root;
  Scene s;
  s.radio = radio::parse_radio(root);
  s.cells = radio::parse_cells(root, s.radio);
  s.cfg = parse_rem_config(root);
  s.cfg.interpolator = interp;
  return s;
}

void learn(RadioMap& map, const Scene& s, int stride = 1) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> n01(0.0, 2.0);
  int k = 0;
  for (double y = -40; y <= 40; y += 20)
    for (double x = -55; x <= 55; x += 0.04 * stride)  // 1 m/s at 25 Hz
      if (k++ % stride == 0)
        for (const auto& c : s.cells) map.add(c.gnb_id, {x, y, 1}, map.model_dbm(c.gnb_id, x, y) + n01(rng));
}

std::vector<RssiSample> epoch_at(const RadioMap& map, const Scene& s, double x, double y) {
  std::vector<RssiSample> rss;
  for (const auto& c : s.cells) rss.push_back({c.gnb_id, map.model_dbm(c.gnb_id, x, y) + 1.0});
  return rss;
}

void BM_Solve(benchmark::State& st) {
  const bool ga = st.range(0) == 1;
  Scene s = load(Interpolator::Kriging);
  RadioMap map(s.cfg, s.radio, s.cells);
  learn(map, s, 5);
  const auto rss = epoch_at(map, s, 3, 2);
  std::mt19937_64 rng(3);
  solve_disc(map, rss, {0, 0}, s.cfg);  // refresh the disc's cells once
  for (auto _ : st) {
    const Solution2d sol = ga ? solve_ga(map, rss, {0, 0}, s.cfg, rng) : solve_disc(map, rss, {0, 0}, s.cfg);
    benchmark::DoNotOptimize(sol.p_AinW);
  }
  st.SetLabel(ga ? "ga (200 x 20, paper)" : "default (disc 25 m, config step)");
}
BENCHMARK(BM_Solve)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_Add(benchmark::State& st) {
  Scene s = load(static_cast<Interpolator>(st.range(0)));
  RadioMap map(s.cfg, s.radio, s.cells);
  double x = -55;
  for (auto _ : st) {
    map.add(1 + static_cast<uint32_t>(st.iterations() % 5), {x, 0, 1}, -90.0);
    x = x > 55 ? -55 : x + 0.04;
  }
  st.SetLabel(to_string(static_cast<Interpolator>(st.range(0))));
}
BENCHMARK(BM_Add)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_Epoch(benchmark::State& st) {
  Scene s = load(static_cast<Interpolator>(st.range(0)));
  RemMapper bem(s.cfg, s.radio, s.cells, nav::EkfConfig{}, {0, 0, 1}, 1);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> n01(0.0, 2.0);
  time::Ns t = 0;
  double x = -55;
  for (auto _ : st) {
    bem.add_localization(t, {x, 0, 0}, Eigen::Quaterniond::Identity());
    RssiEpoch e;
    e.stamp_ns = t;
    for (const auto& c : s.cells) e.rss.push_back({c.gnb_id, bem.map().model_dbm(c.gnb_id, x, 0) + n01(rng)});
    benchmark::DoNotOptimize(bem.add_epoch(e));
    t += 40'000'000;
    x = x > 55 ? -55 : x + 0.04;
  }
  st.SetLabel(std::string(to_string(static_cast<Interpolator>(st.range(0)))) + ": solve + 5 measurements");
}
BENCHMARK(BM_Epoch)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_TileEncode(benchmark::State& st) {
  Scene s = load(static_cast<Interpolator>(st.range(0)));
  RadioMap map(s.cfg, s.radio, s.cells);
  learn(map, s, 5);
  const GridSpec& g = map.grid();
  const uint32_t tile = static_cast<uint32_t>(((0 - g.origin_y_m) / g.resolution_m) / g.tile_cells) * g.tiles_x() +
                        static_cast<uint32_t>(((0 - g.origin_x_m) / g.resolution_m) / g.tile_cells);
  std::size_t bytes = 0;
  for (auto _ : st) {
    st.PauseTiming();
    map.add(1, {0.5, 0.5, 1}, -90.0);  // the tile changed: its cells near the data are stale
    st.ResumeTiming();
    const TileView v = map.tile(1, tile);
    bytes = 6 * 4 + v.mean_dbm.size() * 4 + v.var_db2.size() * 4 + v.count.size() * 2;
    benchmark::DoNotOptimize(v.mean_dbm.data());
  }
  st.counters["tile_bytes"] = static_cast<double>(bytes);
  st.SetLabel(to_string(static_cast<Interpolator>(st.range(0))));
}
BENCHMARK(BM_TileEncode)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_Save(benchmark::State& st) {
  Scene s = load(Interpolator::Kriging);
  RadioMap map(s.cfg, s.radio, s.cells);
  learn(map, s, 1);
  const std::string path = "/tmp/rem_mapper_bench.rem";
  std::string err;
  for (auto _ : st) {
    if (!map.save(path, &err)) st.SkipWithError(err.c_str());
  }
  std::FILE* f = std::fopen(path.c_str(), "rb");
  long size = 0;
  if (f) {
    std::fseek(f, 0, SEEK_END);
    size = std::ftell(f);
    std::fclose(f);
  }
  std::remove(path.c_str());
  st.counters["file_bytes"] = static_cast<double>(size);
  st.counters["measured_cells"] = static_cast<double>(map.measured_cells());
}
BENCHMARK(BM_Save)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
