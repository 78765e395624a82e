// nav::nlos_weighted: the receiver's NLoS score as the moment-matched
// Gaussian of the mixture (1 - s) N(0, sigma^2) + s N(mu_N, sigma_N^2).
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "nr5g/nav/nlos_weighting.hpp"

namespace nr5g {
namespace {

using nav::NlosWeighting;
using nav::RangeMeasurement;

RangeMeasurement range(double rho, double sigma, double score) {
  RangeMeasurement m;
  m.range_m = rho;
  m.sigma_m = sigma;
  m.nlos_score = score;
  return m;
}

TEST(NlosWeighting, MatchesTheMixturesMeanAndVarianceBySampling) {
  const NlosWeighting w{true, 15.0, 20.0};
  std::mt19937_64 rng(5);
  for (double s : {0.1, 0.5, 0.9}) {
    // Draw range errors from the mixture; the weighted range's shift and σ
    // must be their mean and standard deviation.
    std::bernoulli_distribution nlos(s);
    std::normal_distribution<double> los_err(0.0, 0.3), nlos_err(15.0, 20.0);
    const int n = 400000;
    double sum = 0.0, sum2 = 0.0;
    for (int i = 0; i < n; ++i) {
      const double e = nlos(rng) ? nlos_err(rng) : los_err(rng);
      sum += e;
      sum2 += e * e;
    }
    const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
    const RangeMeasurement out = nav::nlos_weighted(range(100.0, 0.3, s), w);
    EXPECT_NEAR(100.0 - out.range_m, mean, 0.1) << "s = " << s;
    EXPECT_NEAR(out.sigma_m, sd, 0.1) << "s = " << s;
  }
}

TEST(NlosWeighting, LeavesARangeAloneWhenOffOrUnscored) {
  const RangeMeasurement m = range(100.0, 0.3, 0.8);
  const RangeMeasurement off = nav::nlos_weighted(m, NlosWeighting{false, 15.0, 20.0});
  EXPECT_EQ(off.range_m, 100.0);
  EXPECT_EQ(off.sigma_m, 0.3);
  const RangeMeasurement unscored =
      nav::nlos_weighted(range(100.0, 0.3, std::numeric_limits<double>::quiet_NaN()), NlosWeighting{true, 15.0, 20.0});
  EXPECT_EQ(unscored.range_m, 100.0);
  EXPECT_EQ(unscored.sigma_m, 0.3);
  const RangeMeasurement los = nav::nlos_weighted(range(100.0, 0.3, 0.0), NlosWeighting{true, 15.0, 20.0});
  EXPECT_EQ(los.range_m, 100.0);
  EXPECT_DOUBLE_EQ(los.sigma_m, 0.3);
}

TEST(NlosWeighting, ConfigRefusesUnknownKeysAndNegativeExcess) {
  EXPECT_THROW(nav::parse_nlos_weighting(config::Node::from_string("{enabled: true, excess_mean: 3}")),
               config::ConfigError);
  EXPECT_THROW(nav::parse_nlos_weighting(config::Node::from_string("{excess_sigma_m: -1}")), config::ConfigError);
  const NlosWeighting w = nav::parse_nlos_weighting(config::Node::from_string("{enabled: true, excess_mean_m: 9}"));
  EXPECT_TRUE(w.enabled);
  EXPECT_EQ(w.excess_mean_m, 9.0);
  EXPECT_EQ(w.excess_sigma_m, 20.0);
}

}  // namespace
}  // namespace nr5g
