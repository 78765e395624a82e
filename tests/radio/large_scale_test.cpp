// TR 38.901 large-scale statistics against hand-computed table values.
#include <gtest/gtest.h>

#include <cmath>

#include "nr5g/radio/large_scale.hpp"

using namespace nr5g::radio;

TEST(LargeScale, LosProbabilityTable7421) {
  // RMa: exp(−(1000 − 10)/1000) = exp(−0.99).
  EXPECT_NEAR(los_probability(Environment::Rma, 1000.0), 0.371577, 1e-6);
  EXPECT_DOUBLE_EQ(los_probability(Environment::Rma, 8.0), 1.0);
  // UMa, hUT <= 13 m: 18/d + exp(−d/63)(1 − 18/d); d = 100: 0.18 + 0.204524·0.82.
  EXPECT_NEAR(los_probability(Environment::Uma, 100.0), 0.347671, 1e-5);
  EXPECT_NEAR(los_probability(Environment::Uma, 1000.0), 0.018, 1e-4);
  EXPECT_DOUBLE_EQ(los_state_correlation_m(Environment::Rma), 60.0);
  EXPECT_DOUBLE_EQ(los_state_correlation_m(Environment::Uma), 50.0);
}

TEST(LargeScale, DelaySpreadTable756) {
  const LogNormalStats rl = delay_spread_stats(Environment::Rma, true, 3.5e9);
  const LogNormalStats rn = delay_spread_stats(Environment::Rma, false, 28e9);
  EXPECT_DOUBLE_EQ(rl.mu_lg, -7.49);
  EXPECT_DOUBLE_EQ(rl.sigma_lg, 0.55);
  EXPECT_DOUBLE_EQ(rl.correlation_m, 50.0);
  EXPECT_DOUBLE_EQ(rn.mu_lg, -7.43);
  EXPECT_DOUBLE_EQ(rn.sigma_lg, 0.48);
  EXPECT_DOUBLE_EQ(rn.correlation_m, 36.0);
  // UMa below 6 GHz takes fc = 6: −6.955 − 0.0963·log10(6) = −7.029936.
  EXPECT_NEAR(delay_spread_stats(Environment::Uma, true, 3.5e9).mu_lg, -7.029936, 1e-6);
  // 28 GHz: −6.955 − 0.0963·1.447158 = −7.094361; NLoS −6.28 − 0.204·1.447158 = −6.575220.
  EXPECT_NEAR(delay_spread_stats(Environment::Uma, true, 28e9).mu_lg, -7.094361, 1e-6);
  EXPECT_NEAR(delay_spread_stats(Environment::Uma, false, 28e9).mu_lg, -6.575220, 1e-6);
  EXPECT_DOUBLE_EQ(delay_spread_stats(Environment::Uma, false, 28e9).sigma_lg, 0.39);
  EXPECT_DOUBLE_EQ(delay_spread_stats(Environment::Uma, false, 28e9).correlation_m, 40.0);
}

TEST(LargeScale, ModelsAndNames) {
  EXPECT_EQ(nlos_path_loss_model(Environment::Rma), PathLossModel::RmaNlos);
  EXPECT_EQ(nlos_path_loss_model(Environment::Uma), PathLossModel::UmaNlos);
  EXPECT_EQ(los_path_loss_model(Environment::Rma), PathLossModel::RmaLos);
  EXPECT_DOUBLE_EQ(k_factor_stats(Environment::Rma).mu_db, 7.0);
  EXPECT_DOUBLE_EQ(k_factor_stats(Environment::Uma).sigma_db, 3.5);
  for (Environment e : {Environment::Rma, Environment::Uma}) EXPECT_EQ(environment_from_string(to_string(e)), e);
  EXPECT_THROW(environment_from_string("umi"), std::invalid_argument);
}

TEST(PathLoss, NlosAtFr2HandComputed) {
  // RMa NLoS at 28 GHz, 1000 m, hBS 25, hUT 1 (h 5, W 20): PL' = 135.3764 + 20·log10(28/3.5) = 153.4382,
  // above the LoS PL there.
  EXPECT_NEAR(rma_nlos_db(1000.0, 25.0, 1.0, 28e9), 153.4382, 1e-3);
  // UMa NLoS at 28 GHz, 1000 m, hUT 1.5: 141.6660 + 20·log10(8) = 159.7278.
  EXPECT_NEAR(uma_nlos_db(1000.0, 25.0, 1.5, 28e9), 159.7278, 1e-3);
}
