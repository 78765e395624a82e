// Path loss against hand-computed values (TR 38.901 Table 7.4.1-1, paper Eq. 13).
#include <gtest/gtest.h>

#include <cmath>

#include "nr5g/radio/link_budget.hpp"
#include "nr5g/radio/path_loss.hpp"

using namespace nr5g::radio;

TEST(PathLoss, Eq13MatchesHandComputation) {
  // 28 + 22·log10(1000) + 20·log10(3.5) = 28 + 66 + 10.8814
  EXPECT_NEAR(uma_los_eq13_db(1000.0, 3.5e9), 104.8814, 1e-3);
  // 28 + 22·2 + 20·log10(29.5) = 28 + 44 + 29.3964
  EXPECT_NEAR(uma_los_eq13_db(100.0, 29.5e9), 101.3964, 1e-3);
}

TEST(PathLoss, UmaLosBreakpointAndClamp) {
  // hUT 1.5: d'BP = 4·24·0.5·3.5e9/c = 560.4 m. 100 m: PL1 with d3D = sqrt(100² + 23.5²).
  EXPECT_NEAR(uma_los_db(100.0, 25.0, 1.5, 3.5e9), 83.1382, 1e-3);
  // 1000 m: PL2 = 28 + 40·log10(d3D) + 20·log10(3.5) − 9·log10(d'BP² + 23.5²)
  EXPECT_NEAR(uma_los_db(1000.0, 25.0, 1.5, 3.5e9), 109.4065, 1e-3);
  // hUT = 1 m is clamped to the model's 1.5 m.
  EXPECT_NEAR(uma_los_db(1000.0, 25.0, 1.0, 3.5e9), 109.4065, 1e-3);
}

TEST(PathLoss, UmaNlosIsMaxOfLosAndNlos) {
  // 13.54 + 39.08·log10(1000.28) + 10.8814
  EXPECT_NEAR(uma_nlos_db(1000.0, 25.0, 1.5, 3.5e9), 141.6660, 1e-3);
  EXPECT_NEAR(uma_nlos_db(50.0, 25.0, 1.5, 3.5e9), 92.5108, 1e-3);
  EXPECT_GE(uma_nlos_db(20.0, 25.0, 1.5, 3.5e9), uma_los_db(20.0, 25.0, 1.5, 3.5e9));
}

TEST(PathLoss, RmaLosAndNlos) {
  // dBP = 2π·25·1·3.5e9/c = 1833.9 m; h = 5 m.
  EXPECT_NEAR(rma_los_db(1000.0, 25.0, 1.0, 3.5e9), 105.4568, 1e-3);
  EXPECT_NEAR(rma_los_db(3000.0, 25.0, 1.0, 3.5e9), 120.5635, 1e-3);  // PL2
  EXPECT_NEAR(rma_nlos_db(1000.0, 25.0, 1.0, 3.5e9), 135.3764, 1e-3);
}

TEST(PathLoss, LosProbabilities) {
  EXPECT_DOUBLE_EQ(uma_los_probability(10.0), 1.0);
  EXPECT_NEAR(uma_los_probability(100.0), 0.347671, 1e-5);
  EXPECT_NEAR(rma_los_probability(500.0), 0.612626, 1e-5);
  EXPECT_DOUBLE_EQ(rma_los_probability(5.0), 1.0);
}

TEST(PathLoss, ModelNamesRoundTrip) {
  for (auto m : {PathLossModel::Eq13, PathLossModel::UmaLos, PathLossModel::UmaNlos, PathLossModel::RmaLos,
                 PathLossModel::RmaNlos})
    EXPECT_EQ(path_loss_model_from_string(to_string(m)), m);
  EXPECT_THROW(path_loss_model_from_string("uma"), std::invalid_argument);
}

TEST(LinkBudget, SnrPerReFromPowerGainsNoiseFigure) {
  const Numerology num = make_numerology(60, 2048, 132, 3.5e9);
  LinkBudget lb;  // 46 dBm, 15 dBi, 0 dBi, NF 7 dB
  const LinkResult r = evaluate_link(lb, 104.8814, num, 1584);
  EXPECT_NEAR(r.rx_power_dbm, 46 + 15 - 104.8814, 1e-9);
  EXPECT_NEAR(r.noise_power_dbm, -174 + 10 * std::log10(95.04e6) + 7, 1e-9);
  EXPECT_NEAR(r.snr_re_db, r.rx_power_dbm - r.noise_power_dbm, 1e-9);
  EXPECT_NEAR(r.snr_out_db, r.snr_re_db + 10 * std::log10(1584.0), 1e-9);
  EXPECT_NEAR(r.snr_re_db, 43.3, 0.1);
}
