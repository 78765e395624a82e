// Interpolation of the residual on a synthetic shadowed field (exponential
// covariance, 4 dB, 37 m: TR 38.901 UMa/RMa LoS) sampled along a lawnmower
// path with 2 dB noise: IDW and kriging beat the model-only prior at
// held-out cells, and the kriging variance is consistent.
#include <gtest/gtest.h>

#include "rem_test_util.hpp"

using namespace nr5g;
using namespace nr5g::rem_mapper;

namespace {

struct Scores {
  double rmse_prior = 0, rmse_map = 0, nees = 0;
  int n = 0;
};

Scores run(Interpolator interp, uint64_t seed) {
  test::Scene s = test::small_setup();
  s.cfg.interpolator = interp;
  s.cfg.kriging_sigma_db = 4.0;
  s.cfg.kriging_correlation_m = 37.0;
  s.cfg.rssi_sigma_db = 2.0;
  RadioMap map(s.cfg, s.radio, s.cells);
  std::vector<test::ShadowField> sf;
  for (std::size_t i = 0; i < s.cells.size(); ++i) sf.emplace_back(4.0, 37.0, 256, seed * 10 + i);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  // Rows 20 m apart (y = -80 ... 80), 0.5 m spacing: the robot's path.
  for (double y = -80; y <= 80; y += 20)
    for (double x = -90; x <= 90; x += 0.5)
      for (std::size_t i = 0; i < s.cells.size(); ++i) {
        const auto& c = s.cells[i];
        map.add(c.gnb_id, {x, y, 1}, test::emulator_rssi_dbm(s, c, x, y, 1.0) + sf[i].at(x, y) + 2.0 * n01(rng));
      }
  // Held-out cells: between the rows (centre 7.5 m from the nearest row),
  // inside the swept x range.
  Scores sc;
  const GridSpec& g = map.grid();
  for (std::size_t i = 0; i < s.cells.size(); ++i)
    for (uint32_t iy = 0; iy < g.height; ++iy)
      for (uint32_t ix = 0; ix < g.width; ++ix) {
        const double x = g.cell_x_m(ix), y = g.cell_y_m(iy);
        const double dr = std::abs(std::remainder(y, 20.0));
        if (std::abs(x) > 85 || std::abs(y) > 85 || dr < 7.0) continue;
        double var = 0;
        uint32_t n = 0;
        const double m = map.cell_mean_dbm(s.cells[i].gnb_id, ix, iy, &var, &n);
        EXPECT_EQ(n, 0u);
        const double truth = test::emulator_rssi_dbm(s, s.cells[i], x, y, 1.0) + sf[i].at(x, y);
        const double prior = test::emulator_rssi_dbm(s, s.cells[i], x, y, 1.0);
        sc.rmse_prior += (truth - prior) * (truth - prior);
        sc.rmse_map += (truth - m) * (truth - m);
        sc.nees += (truth - m) * (truth - m) / var;
        ++sc.n;
      }
  sc.rmse_prior = std::sqrt(sc.rmse_prior / sc.n);
  sc.rmse_map = std::sqrt(sc.rmse_map / sc.n);
  sc.nees /= sc.n;
  return sc;
}

}  // namespace

TEST(RemInterpolation, IdwAndKrigingBeatThePriorAtHeldOutCells) {
  for (uint64_t seed : {1u, 2u, 3u}) {
    const Scores k = run(Interpolator::Kriging, seed);
    const Scores w = run(Interpolator::Idw, seed);
    std::printf(
        "seed %llu: held-out RMSE prior %.2f dB, IDW %.2f dB, kriging %.2f dB "
        "(kriging NEES %.2f, IDW %.2f, %d cells)\n",
        static_cast<unsigned long long>(seed), k.rmse_prior, w.rmse_map, k.rmse_map, k.nees, w.nees, k.n);
    EXPECT_GT(k.rmse_prior, 2.0);
    EXPECT_LT(w.rmse_map, 0.8 * w.rmse_prior);
    EXPECT_LT(k.rmse_map, 0.7 * k.rmse_prior);
    EXPECT_LE(k.rmse_map, w.rmse_map * 1.05);
    // The kriging variance is consistent: normalised squared error ~ 1.
    EXPECT_GT(k.nees, 0.5);
    EXPECT_LT(k.nees, 1.6);
  }
}
