// Multilateration at the paper's geometry: LS reaches σ·HDOP, TDoA recovers
// the clock bias, the GA converges.
#include <gtest/gtest.h>

#include "nr5g/radio/bounds.hpp"
#include "nr5g/ue_receiver/genetic_fix.hpp"
#include "nr5g/ue_receiver/position_fix.hpp"
#include "radio_test_util.hpp"

using namespace nr5g;
using namespace nr5g::ue_receiver;

namespace {

std::vector<RangeMeasurement> ranges(const Eigen::Vector3d& p, double sigma, double bias, std::mt19937_64& rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<RangeMeasurement> out;
  uint32_t id = 1;
  for (const auto& g : radio::test::paper_gnbs())
    out.push_back({id++, g, (p - g).norm() + bias + sigma * n01(rng), sigma});
  return out;
}

}  // namespace

TEST(LeastSquaresFix, ReachesSigmaTimesHdopAtPaperGeometry) {
  std::mt19937_64 rng(17);
  const double sigma = 0.5, z_sigma = 0.5;
  LeastSquaresConfig cfg;
  cfg.z_prior_sigma_m = z_sigma;
  for (const Eigen::Vector3d& truth : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(50, -40, 1)}) {
    double se = 0.0;
    const int n = 1500;
    for (int i = 0; i < n; ++i) {
      // The z prior is itself uncertain: draw it around the truth.
      const double z_prior = truth.z() + z_sigma * std::normal_distribution<double>(0, 1)(rng);
      const MlatSolution f =
          solve_least_squares(ranges(truth, sigma, 0.0, rng), cfg, Eigen::Vector3d(0, 0, 1), z_prior);
      ASSERT_TRUE(f.ok);
      se += (f.p_UinW - truth).head<2>().squaredNorm();
    }
    const double rmse = std::sqrt(se / n);
    const radio::GeometryBound b =
        radio::position_bound(radio::test::paper_gnbs(), std::vector<double>(5, sigma), truth, false, z_sigma);
    std::printf("LS at (%.0f, %.0f): 2D RMSE %.4f m, sigma*HDOP %.4f m\n", truth.x(), truth.y(), rmse, b.heb_m);
    EXPECT_NEAR(rmse, b.heb_m, 0.1 * b.heb_m);
  }
}

TEST(LeastSquaresFix, CovarianceIsTheBound) {
  std::mt19937_64 rng(3);
  const Eigen::Vector3d truth(10, 20, 1);
  LeastSquaresConfig cfg;
  cfg.z_prior_sigma_m = 0.5;
  const MlatSolution f = solve_least_squares(ranges(truth, 0.2, 0.0, rng), cfg, {0, 0, 1}, 1.0);
  const radio::GeometryBound b =
      radio::position_bound(radio::test::paper_gnbs(), std::vector<double>(5, 0.2), f.p_UinW, false, 0.5);
  EXPECT_TRUE((f.cov_p_m2 - b.cov_p_m2).norm() < 1e-9 * b.cov_p_m2.norm());
}

TEST(LeastSquaresFix, TdoaRecoversClockBias) {
  std::mt19937_64 rng(23);
  const Eigen::Vector3d truth(-30, 25, 1);
  LeastSquaresConfig cfg;
  cfg.model = RangeModel::Tdoa;
  cfg.z_prior_sigma_m = 0.1;
  const double bias = 123.4;  // metres (412 ns of UE clock offset)
  const MlatSolution f = solve_least_squares(ranges(truth, 0.1, bias, rng), cfg, {0, 0, 1}, 1.0);
  ASSERT_TRUE(f.ok);
  EXPECT_NEAR(f.clock_bias_m, bias, 4.0 * std::sqrt(f.clock_bias_var_m2));
  EXPECT_LT((f.p_UinW - truth).head<2>().norm(), 4.0 * std::sqrt(f.cov_p_m2.topLeftCorner<2, 2>().trace()));
  // The same ranges in ToA mode are far off: the bias is not a position.
  cfg.model = RangeModel::Toa;
  const MlatSolution g = solve_least_squares(ranges(truth, 0.1, bias, rng), cfg, {0, 0, 1}, 1.0);
  EXPECT_GT((g.p_UinW - truth).head<2>().norm(), 5.0);
}

TEST(LeastSquaresFix, TooFewRangesGiveNoFix) {
  std::mt19937_64 rng(1);
  auto r = ranges({0, 0, 1}, 0.1, 0.0, rng);
  r.resize(2);
  EXPECT_FALSE(solve_least_squares(r, LeastSquaresConfig{}, {0, 0, 1}, 1.0).ok);
}

TEST(GeneticFix, ConvergesWithinOneCentimetreOnExactRanges) {
  std::mt19937_64 rng(8);
  GeneticConfig cfg;  // population 200, elite 5 %, 100 generations
  double worst = 0.0;
  for (const Eigen::Vector3d& truth :
       {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(40, -30, 1), Eigen::Vector3d(-55, 40, 1)}) {
    const MlatSolution f =
        solve_genetic(ranges(truth, 0.0, 0.0, rng), cfg, Eigen::Vector3d(truth.x() + 12, truth.y() - 9, 1), rng);
    ASSERT_TRUE(f.ok);
    worst = std::max(worst, (f.p_UinW - truth).head<2>().norm());
  }
  std::printf("GA worst 2D error on exact ranges: %.5f m\n", worst);
  EXPECT_LT(worst, 0.01);
}

TEST(GeneticFix, NoisyRangesNearLeastSquaresAccuracy) {
  std::mt19937_64 rng(9);
  const Eigen::Vector3d truth(5, 5, 1);
  double se_ga = 0, se_ls = 0;
  const int n = 150;
  LeastSquaresConfig ls;
  ls.z_prior_sigma_m = 0.0;  // the GA solves z freely too
  for (int i = 0; i < n; ++i) {
    const auto r = ranges(truth, 0.5, 0.0, rng);
    se_ga += (solve_genetic(r, GeneticConfig{}, {0, 0, 1}, rng).p_UinW - truth).head<2>().squaredNorm();
    se_ls += (solve_least_squares(r, ls, {0, 0, 1}, 1.0).p_UinW - truth).head<2>().squaredNorm();
  }
  std::printf("GA 2D RMSE %.4f m, LS (z free) %.4f m\n", std::sqrt(se_ga / n), std::sqrt(se_ls / n));
  EXPECT_LT(std::sqrt(se_ga / n), 1.2 * std::sqrt(se_ls / n) + 0.02);
}

TEST(GeneticFix, FitnessScaledCovarianceGrowsWithResiduals) {
  std::mt19937_64 rng(10);
  const Eigen::Vector3d p0(0, 0, 1);
  const MlatSolution a = solve_genetic(ranges(p0, 0.1, 0.0, rng), GeneticConfig{}, p0, rng);
  const MlatSolution b = solve_genetic(ranges(p0, 2.0, 0.0, rng), GeneticConfig{}, p0, rng);
  const double ta = a.cov_p_m2.topLeftCorner<2, 2>().trace();
  const double tb = b.cov_p_m2.topLeftCorner<2, 2>().trace();
  EXPECT_GT(tb, ta);
}
