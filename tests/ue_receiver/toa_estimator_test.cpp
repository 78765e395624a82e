// The ToA estimators against the bound (Monte Carlo, single path, fixed seeds).
#include <gtest/gtest.h>

#include "nr5g/radio/bounds.hpp"
#include "nr5g/ue_receiver/toa_estimator.hpp"
#include "radio_test_util.hpp"

using namespace nr5g;
using namespace nr5g::ue_receiver;

namespace {

radio::RadioConfig fr1() {
  radio::RadioConfig r;
  r.numerology = radio::make_numerology(60, 2048, 132, 3.5e9);
  return r;
}

struct Stats {
  double mean = 0, std = 0;
};
Stats stats(const std::vector<double>& e) {
  Stats s;
  for (double v : e) s.mean += v;
  s.mean /= static_cast<double>(e.size());
  for (double v : e) s.std += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(s.std / static_cast<double>(e.size() - 1));
  return s;
}

}  // namespace

TEST(ToaEstimator, DefaultUnbiasedAndWithinOnePointFiveCrlbAboveTenDb) {
  const radio::RadioConfig radio = fr1();
  ToaEstimatorConfig cfg;
  cfg.min_snr_db = -100.0;  // keep every trial: the estimate, not the detector, is tested
  ToaEstimator est(radio, cfg);
  const auto ref = radio::prs_resource_elements(radio.prs, 101, 0);
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> range(900.0, 1150.0);
  const double c = radio::kSpeedOfLight_mps;
  // 11 dB is reported, not asserted: it sits in the ML threshold region of a
  // ±500 ns search window (noise peaks win now and then).
  for (double snr_db : {11.0, 13.0, 20.0, 30.0, 40.0}) {
    const int n = 300;
    std::vector<double> err;
    for (int i = 0; i < n; ++i) {
      const double tau = range(rng) / c;
      const auto y = radio::test::single_path(ref, radio.numerology.scs_hz(), tau, snr_db, rng);
      const ToaEstimate e = est.estimate(y, ref, tau + 50e-9);
      ASSERT_TRUE(e.ok) << snr_db;
      err.push_back(c * (e.toa_s - tau));
    }
    const Stats s = stats(err);
    const double crlb = radio::range_crlb_m(est.rms_bandwidth_hz(), radio::db_to_linear(snr_db));
    std::printf("SNR_out %4.1f dB: bias %+.4f m, std %.4f m, CRLB %.4f m, ratio %.3f\n", snr_db, s.mean, s.std, crlb,
                s.std / crlb);
    if (snr_db < 12.0) continue;
    EXPECT_LT(s.std, 1.5 * crlb) << snr_db;
    EXPECT_LT(std::abs(s.mean), 4.0 * s.std / std::sqrt(n) + 0.05 * crlb) << snr_db;
  }
}

TEST(ToaEstimator, EstimatedSnrTracksTrueSnr) {
  const radio::RadioConfig radio = fr1();
  ToaEstimator est(radio, ToaEstimatorConfig{});
  const auto ref = radio::prs_resource_elements(radio.prs, 7, 3);
  std::mt19937_64 rng(5);
  for (double snr_db : {15.0, 25.0, 35.0}) {
    const auto y = radio::test::single_path(ref, radio.numerology.scs_hz(), 3.1e-6, snr_db, rng);
    EXPECT_NEAR(est.estimate(y, ref).snr_out_db, snr_db, 1.0);
  }
}

// At the paper's 74-76 dB the delay profile's median bin is the strongest
// path's sidelobes, not noise; the SNR (and so the reported CRLB, the range
// sigma the EKF and smoother weight with) comes from the residual channel
// once the path is removed. Before: 60 dB reported at 75 dB, sigma 5x the error.
TEST(ToaEstimator, ReportedSnrAndSigmaHoldAtHighSnr) {
  const radio::RadioConfig radio = fr1();
  ToaEstimatorConfig cfg;
  cfg.range_sigma_floor_m = 1e-9;
  ToaEstimator est(radio, cfg);
  const auto ref = radio::prs_resource_elements(radio.prs, 101, 0);
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> range(900.0, 1150.0);
  const double c = radio::kSpeedOfLight_mps;
  for (double snr_db : {45.0, 60.0, 75.0}) {
    const int n = 100;
    double se = 0.0, s2 = 0.0, snr_sum = 0.0;
    for (int i = 0; i < n; ++i) {
      const double tau = range(rng) / c;
      const auto y = radio::test::single_path(ref, radio.numerology.scs_hz(), tau, snr_db, rng);
      const ToaEstimate e = est.estimate(y, ref, tau + 20e-9);
      ASSERT_TRUE(e.ok) << snr_db;
      se += std::pow(c * (e.toa_s - tau), 2);
      s2 += e.range_sigma_m * e.range_sigma_m;
      snr_sum += e.snr_out_db;
    }
    const double rmse = std::sqrt(se / n), sigma = std::sqrt(s2 / n);
    std::printf("SNR_out %.0f dB: reported %.2f dB, range RMSE %.3g m, reported sigma %.3g m\n", snr_db, snr_sum / n,
                rmse, sigma);
    EXPECT_NEAR(snr_sum / n, snr_db, 1.0) << snr_db;
    EXPECT_GT(sigma, 0.75 * rmse) << snr_db;
    EXPECT_LT(sigma, 1.33 * rmse) << snr_db;
  }
}

TEST(ToaEstimator, WholeSampleErrorStdIsSampleOverSqrt12) {
  const radio::RadioConfig radio = fr1();
  ToaEstimatorConfig cfg;
  cfg.method = ToaMethod::WholeSamplePeak;
  ToaEstimator est(radio, cfg);
  const auto ref = radio::prs_resource_elements(radio.prs, 101, 0);
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> range(900.0, 1150.0);
  const double c = radio::kSpeedOfLight_mps;
  std::vector<double> err;
  for (int i = 0; i < 1500; ++i) {
    const double tau = range(rng) / c;  // uniform sub-sample offset
    const auto y = radio::test::single_path(ref, radio.numerology.scs_hz(), tau, 45.0, rng);
    const ToaEstimate e = est.estimate(y, ref, tau);
    ASSERT_TRUE(e.ok);
    err.push_back(c * (e.toa_s - tau));
  }
  const Stats s = stats(err);
  const double expected = radio.numerology.range_per_sample_m() / std::sqrt(12.0);  // 0.70 m
  std::printf("whole-sample: bias %+.4f m, std %.4f m, Δ/√12 %.4f m\n", s.mean, s.std, expected);
  EXPECT_NEAR(s.std, expected, 0.1 * expected);
  EXPECT_LT(std::abs(s.mean), 0.1);
}

TEST(ToaEstimator, UnwrapsTheSymbolAmbiguityWithTheExpectedDelay) {
  // 240 kHz (the paper's FR2): T_u·c = 1249 m, less than a 1300 m range.
  radio::RadioConfig radio;
  radio.numerology = radio::make_numerology(240, 4096, 132, 29.5e9, true);
  ToaEstimator est(radio, ToaEstimatorConfig{});
  const auto ref = radio::prs_resource_elements(radio.prs, 3, 0);
  std::mt19937_64 rng(1);
  const double c = radio::kSpeedOfLight_mps;
  const double tau = 1300.0 / c;
  const auto y = radio::test::single_path(ref, radio.numerology.scs_hz(), tau, 30.0, rng);
  EXPECT_NEAR(c * est.estimate(y, ref, 1200.0 / c).toa_s, 1300.0, 0.05);
  EXPECT_NEAR(c * est.estimate(y, ref).toa_s, 1300.0 - c / radio.numerology.scs_hz(), 0.05);
}

TEST(ToaEstimator, FindsFirstPathBeforeStrongerEcho) {
  const radio::RadioConfig radio = fr1();
  ToaEstimator est(radio, ToaEstimatorConfig{});
  const auto ref = radio::prs_resource_elements(radio.prs, 9, 0);
  std::mt19937_64 rng(3);
  const double c = radio::kSpeedOfLight_mps, tau = 1000.0 / c;
  auto los = radio::test::single_path(ref, radio.numerology.scs_hz(), tau, 37.0, rng);
  const auto echo = radio::test::single_path(ref, radio.numerology.scs_hz(), tau + 150e-9, 40.0, rng);
  for (std::size_t i = 0; i < los.size(); ++i) los[i] += echo[i];  // noise doubles: fine
  EXPECT_NEAR(c * est.estimate(los, ref, tau).toa_s, 1000.0, 0.3);
  ToaEstimatorConfig peak;
  peak.method = ToaMethod::WholeSamplePeak;
  ToaEstimator strongest(radio, peak);
  EXPECT_NEAR(c * strongest.estimate(los, ref, tau).toa_s, 1000.0 + 150e-9 * c, 2.5);
}

TEST(ToaEstimator, NoiseOnlyIsLowSnr) {
  const radio::RadioConfig radio = fr1();
  ToaEstimator est(radio, ToaEstimatorConfig{});
  const auto ref = radio::prs_resource_elements(radio.prs, 9, 0);
  std::mt19937_64 rng(4);
  const auto y = radio::test::single_path(ref, radio.numerology.scs_hz(), 1e-6, -60.0, rng);
  EXPECT_FALSE(est.estimate(y, ref).ok);
}
