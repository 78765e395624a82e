// RSSI positioning on model data (no shadowing, 2 dB noise) with gNBs
// 150-200 m away so that RSSI carries position information within R_s:
// both solvers stay in the disc, the default solver is no less accurate than
// the paper's GA and its covariance is honest (NEES).
#include <gtest/gtest.h>

#include "rem_test_util.hpp"

using namespace nr5g;
using namespace nr5g::rem_mapper;

namespace {

test::Scene near_setup() {
  test::Scene s = test::small_setup();
  const double xy[5][2] = {{180, -150}, {-170, -160}, {200, 20}, {-150, 160}, {60, 190}};
  for (std::size_t i = 0; i < 5; ++i) {
    s.cells[i].p_GinW.x() = xy[i][0];
    s.cells[i].p_GinW.y() = xy[i][1];
  }
  s.cfg.kriging_sigma_db = 0.5;  // the map knows the model is right (no shadowing in the data)
  return s;
}

}  // namespace

TEST(RemPositioning, DefaultIsNoLessAccurateThanTheGaAndHonest) {
  const test::Scene s = near_setup();
  const RadioMap map(s.cfg, s.radio, s.cells);
  std::mt19937_64 rng(2024), ga_rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0), uc(-60.0, 60.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double R = s.cfg.search_radius_m;
  double se_d = 0, se_ga = 0, se_c = 0, nees = 0;
  const int trials = 200;
  for (int t = 0; t < trials; ++t) {
    // The truth uniform in the disc around the FEB estimate (the prior the
    // default solver assumes).
    const Eigen::Vector2d c(uc(rng), uc(rng));
    Eigen::Vector2d d;
    do d = Eigen::Vector2d(u(rng), u(rng));
    while (d.norm() > 1.0);
    const Eigen::Vector2d truth = c + R * d;
    std::vector<RssiSample> rss;
    for (const auto& cell : s.cells)
      rss.push_back({cell.gnb_id, test::emulator_rssi_dbm(s, cell, truth.x(), truth.y(), 1.0) + 2.0 * n01(rng)});
    const Solution2d a = solve_disc(map, rss, c, s.cfg);
    const Solution2d g = solve_ga(map, rss, c, s.cfg, ga_rng);
    ASSERT_TRUE(a.ok);
    ASSERT_TRUE(g.ok);
    EXPECT_LE((a.p_AinW - c).norm(), R + 1e-9);
    EXPECT_LE((g.p_AinW - c).norm(), R + 1e-9);
    EXPECT_EQ(a.n_gnbs, 5u);
    se_d += (a.p_AinW - truth).squaredNorm();
    se_ga += (g.p_AinW - truth).squaredNorm();
    se_c += (c - truth).squaredNorm();
    const Eigen::Vector2d e = a.p_AinW - truth;
    nees += e.dot(a.cov.inverse() * e);
  }
  const double rmse_d = std::sqrt(se_d / trials), rmse_ga = std::sqrt(se_ga / trials),
               rmse_c = std::sqrt(se_c / trials);
  nees /= trials;
  std::printf(
      "RSSI positioning, %d trials, R_s %.0f m: RMSE default %.2f m, GA %.2f m, "
      "FEB centre %.2f m; default NEES %.2f (2 expected)\n",
      trials, R, rmse_d, rmse_ga, rmse_c, nees);
  EXPECT_LE(rmse_d, rmse_ga);
  EXPECT_LT(rmse_d, rmse_c);
  EXPECT_GT(nees, 1.5);
  EXPECT_LT(nees, 2.6);
}

TEST(RemPositioning, NoiseFreeDataConvergesToTheTruth) {
  const test::Scene s = near_setup();
  RemConfig cfg = s.cfg;
  cfg.rssi_sigma_db = 0.1;  // the data are exact and so is the model: a sharp likelihood
  cfg.kriging_sigma_db = 0.05;
  cfg.grid_step_m = 0.25;
  const RadioMap map(cfg, s.radio, s.cells);
  std::mt19937_64 rng(3);
  const Eigen::Vector2d truth(12.0, -8.0), c(0.0, 0.0);
  std::vector<RssiSample> rss;
  for (const auto& cell : s.cells)
    rss.push_back({cell.gnb_id, test::emulator_rssi_dbm(s, cell, truth.x(), truth.y(), 1.0)});
  const Solution2d a = solve_disc(map, rss, c, cfg);
  const Solution2d g = solve_ga(map, rss, c, cfg, rng);
  EXPECT_LT((a.p_AinW - truth).norm(), 0.3);
  EXPECT_LT((g.p_AinW - truth).norm(), 0.5);
  EXPECT_LT(g.fitness_db, 0.05);
}

TEST(RemPositioning, UninformativeRssiGivesTheDiscCovariance) {
  // The paper's geometry (gNBs ~1 km away): over 25 m the RSSI changes by
  // ~0.3 dB against 2 dB noise, so the posterior is nearly the disc prior.
  const test::Scene s = test::small_setup();
  const RadioMap map(s.cfg, s.radio, s.cells);
  std::vector<RssiSample> rss;
  for (const auto& cell : s.cells) rss.push_back({cell.gnb_id, test::emulator_rssi_dbm(s, cell, 5, 5, 1.0)});
  const Solution2d a = solve_disc(map, rss, {0, 0}, s.cfg);
  const double R = s.cfg.search_radius_m;
  EXPECT_GT(a.cov(0, 0), 0.7 * R * R / 4);
  EXPECT_LT(a.cov(0, 0), 1.1 * R * R / 4);
  EXPECT_GT(a.cov(1, 1), 0.7 * R * R / 4);
}

TEST(RemPositioning, TooFewValidGnbsFails) {
  const test::Scene s = test::small_setup();
  const RadioMap map(s.cfg, s.radio, s.cells);
  std::mt19937_64 rng(1);
  const std::vector<RssiSample> rss = {{1, -80}, {2, std::numeric_limits<double>::quiet_NaN()}, {77, -80}};
  EXPECT_FALSE(solve_disc(map, rss, {0, 0}, s.cfg).ok);
  EXPECT_FALSE(solve_ga(map, rss, {0, 0}, s.cfg, rng).ok);
}
