// The NLoS evidence of the ToA estimator (docs/radio.md, "NLoS evidence") on
// synthetic channels with known paths, and the detector on TR 38.901 TDL-A
// (NLoS) against TDL-D (LoS) channels at the same SNR. gnb_emulator's TDL
// tables are used as the source of the profiles only.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "nr5g/gnb_emulator/tdl.hpp"
#include "nr5g/ue_receiver/nlos_detector.hpp"
#include "nr5g/ue_receiver/toa_estimator.hpp"
#include "nr5g/ue_receiver/ue_receiver_config.hpp"
#include "radio_test_util.hpp"

using namespace nr5g;
using namespace nr5g::ue_receiver;

namespace {

radio::RadioConfig fr1() {  // field_fr1 / rma_fr1: 60 kHz, 132 PRBs (95 MHz)
  radio::RadioConfig r;
  r.numerology = radio::make_numerology(60, 2048, 132, 3.5e9);
  return r;
}

radio::RadioConfig fr2() {  // field_fr2 / rma_fr2: 120 kHz, 264 PRBs (380 MHz)
  radio::RadioConfig r;
  r.numerology = radio::make_numerology(120, 4096, 264, 29.5e9);
  r.prs.n_prb = 264;
  return r;
}

/// Amplitude per RE of a path with output SNR `snr_out_db` over all REs.
double amp(double snr_out_db, std::size_t n_re) {
  return std::sqrt(std::pow(10.0, 0.1 * snr_out_db) / static_cast<double>(n_re));
}

/// Two paths' rms delay spread: Δ·√(p1 p2)/(p1 + p2).
double two_path_spread(double delta_s, double p1, double p2) { return delta_s * std::sqrt(p1 * p2) / (p1 + p2); }

}  // namespace

TEST(NlosEvidence, SinglePathIsOnePathWithNoSpread) {
  for (const radio::RadioConfig& radio : {fr1(), fr2()}) {
    ToaEstimator est(radio, ToaEstimatorConfig{});
    const auto ref = radio::prs_resource_elements(radio.prs, 101, 0);
    const double scs = radio.numerology.scs_hz();
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> range(900.0, 1150.0), phase(0.0, 2.0 * M_PI);
    for (double snr_db : {25.0, 40.0, 75.0}) {
      double worst_spread = 0.0;
      for (int i = 0; i < 30; ++i) {
        const double tau = range(rng) / radio::kSpeedOfLight_mps;
        const auto y = radio::test::multipath(ref, scs, {{tau, std::polar(amp(snr_db, ref.size()), phase(rng))}}, rng);
        const ToaEstimate e = est.estimate(y, ref, tau + 30e-9);
        ASSERT_TRUE(e.ok);
        ASSERT_TRUE(e.evidence.valid());
        EXPECT_EQ(e.evidence.first_path_rel_db, 0.0) << snr_db;
        EXPECT_EQ(e.evidence.strongest_delay_s, 0.0) << snr_db;
        worst_spread = std::max(worst_spread, e.evidence.rms_delay_spread_s);
      }
      // The fitted path is cancelled from the profile: no sinc sidelobe or
      // noise bin above the thresholds is left to widen it.
      std::printf("%.0f kHz, SNR_out %.0f dB: largest rms delay spread of 30 single paths %.3g ns\n", scs / 1e3, snr_db,
                  1e9 * worst_spread);
      EXPECT_LT(worst_spread, 0.5e-9) << snr_db;
    }
  }
}

TEST(NlosEvidence, WeakFirstPathBeforeAStrongerOne) {
  // A first path 3 dB under a path 150 ns after it (the ToA estimator takes
  // the first; FindsFirstPathBeforeStrongerEcho): ratio, delay and the two
  // paths' spread.
  for (const radio::RadioConfig& radio : {fr1(), fr2()}) {
    ToaEstimator est(radio, ToaEstimatorConfig{});
    const auto ref = radio::prs_resource_elements(radio.prs, 9, 0);
    const double scs = radio.numerology.scs_hz();
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> range(900.0, 1150.0), phase(0.0, 2.0 * M_PI);
    const double delta = 150e-9, p1 = std::pow(10.0, 3.7), p2 = std::pow(10.0, 4.0);  // 37 dB, 40 dB
    for (int i = 0; i < 20; ++i) {
      const double tau = range(rng) / radio::kSpeedOfLight_mps;
      const auto y = radio::test::multipath(ref, scs,
                                            {{tau, std::polar(amp(37.0, ref.size()), phase(rng))},
                                             {tau + delta, std::polar(amp(40.0, ref.size()), phase(rng))}},
                                            rng);
      const ToaEstimate e = est.estimate(y, ref, tau);
      ASSERT_TRUE(e.ok);
      EXPECT_NEAR(e.toa_s, tau, 0.3 / radio::kSpeedOfLight_mps);
      EXPECT_NEAR(e.evidence.first_path_rel_db, -3.0, 0.3);
      EXPECT_NEAR(e.evidence.strongest_delay_s, delta, 0.5e-9);
      const double ds = two_path_spread(delta, p1, p2);  // 70.7 ns
      EXPECT_NEAR(e.evidence.rms_delay_spread_s, ds, 0.03 * ds);
    }
  }
}

TEST(NlosEvidence, ThePowerDelayProfileKeepsOnlyTheStatedDynamicRange) {
  // A −25 dB echo 100 ns after the only strong path: outside 20 dB of
  // dynamic range it does not count, inside 40 dB it does. The first-path
  // search (10 dB) never takes it.
  const radio::RadioConfig radio = fr1();
  const auto ref = radio::prs_resource_elements(radio.prs, 9, 0);
  const double scs = radio.numerology.scs_hz();
  ToaEstimatorConfig narrow, wide;
  narrow.evidence_dynamic_range_db = 20.0;
  wide.evidence_dynamic_range_db = 40.0;
  ToaEstimator narrow_est(radio, narrow), wide_est(radio, wide);
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * M_PI);
  const double tau = 1000.0 / radio::kSpeedOfLight_mps;
  const double full = two_path_spread(100e-9, 1.0, std::pow(10.0, -2.5));  // 5.6 ns if all its energy counted
  for (int i = 0; i < 10; ++i) {
    const auto y = radio::test::multipath(ref, scs,
                                          {{tau, std::polar(amp(60.0, ref.size()), phase(rng))},
                                           {tau + 100e-9, std::polar(amp(35.0, ref.size()), phase(rng))}},
                                          rng);
    const ToaEstimate n = narrow_est.estimate(y, ref, tau), w = wide_est.estimate(y, ref, tau);
    EXPECT_EQ(n.evidence.first_path_rel_db, 0.0);
    EXPECT_EQ(w.evidence.strongest_delay_s, 0.0);
    EXPECT_LT(n.evidence.rms_delay_spread_s, 0.5e-9);
    EXPECT_GT(w.evidence.rms_delay_spread_s, 0.5 * full);
    EXPECT_LT(w.evidence.rms_delay_spread_s, 1.05 * full);
  }
}

TEST(NlosEvidence, NoneFromTheWholeSampleEstimator) {
  const radio::RadioConfig radio = fr1();
  ToaEstimatorConfig cfg;
  cfg.method = ToaMethod::WholeSamplePeak;
  ToaEstimator est(radio, cfg);
  const auto ref = radio::prs_resource_elements(radio.prs, 9, 0);
  std::mt19937_64 rng(2);
  const auto y = radio::test::single_path(ref, radio.numerology.scs_hz(), 3e-6, 40.0, rng);
  const ToaEstimate e = est.estimate(y, ref);
  ASSERT_TRUE(e.ok);
  EXPECT_FALSE(e.evidence.valid());
  EXPECT_TRUE(std::isnan(nlos_score(e.evidence, e.snr_out_db, NlosDetectorConfig{})));
}

TEST(NlosDetector, ScoreIsTheLogisticOfTheFeatures) {
  NlosEvidence ev;
  ev.first_path_rel_db = -4.0;
  ev.strongest_delay_s = 20e-9;
  ev.rms_delay_spread_s = 30e-9;
  ev.kurtosis = 100.0;
  NlosDetectorConfig cfg;
  cfg.intercept = 0.5;
  const double w[] = {-0.1, 0.02, 0.03, -1.5, -0.05};
  std::copy(std::begin(w), std::end(w), cfg.weights);
  const double z = 0.5 + (-0.1) * (-4.0) + 0.02 * 20.0 + 0.03 * 30.0 + (-1.5) * 2.0 + (-0.05) * 30.0;
  EXPECT_NEAR(nlos_score(ev, 30.0, cfg), 1.0 / (1.0 + std::exp(-z)), 1e-12);
  cfg.enabled = false;
  EXPECT_TRUE(std::isnan(nlos_score(ev, 30.0, cfg)));
  cfg.enabled = true;
  EXPECT_TRUE(std::isnan(nlos_score(ev, std::nan(""), cfg)));
  ev.kurtosis = std::nan("");
  EXPECT_TRUE(std::isnan(nlos_score(ev, 30.0, cfg)));
}

namespace {

/// One draw of a TDL channel (Rayleigh taps, the specular one uniform-phase)
/// with the profile's whole power at `snr_out_db`.
std::vector<radio::test::TestPath> draw(const std::vector<gnb_emulator::TdlTap>& taps, double tau_s, double snr_out_db,
                                        std::size_t n_re, std::mt19937_64& rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * M_PI);
  const double a = amp(snr_out_db, n_re);
  std::vector<radio::test::TestPath> out;
  for (const auto& t : taps) {
    const std::complex<double> g =
        t.specular ? std::polar(1.0, phase(rng)) : std::complex<double>(n01(rng), n01(rng)) / std::sqrt(2.0);
    out.push_back({tau_s + t.delay_s, a * std::sqrt(t.power) * g});
  }
  return out;
}

}  // namespace

// The TR 38.901 profiles rma_fr1 draws (TDL-A NLoS at the RMa NLoS median DS
// 37 ns, TDL-D LoS at the LoS median 32 ns with the table's median K 7 dB).
// Both at one SNR (45 dB, above the LoS links' median of 42 dB on rma_fr1's
// tuning drops), so the link budget cannot tell them apart and only the
// profile's shape can. (At lower SNR the shipped detector flags nearly every
// range: it leans on the SNR, which on rma_fr1 is 11-14 dB lower for NLoS
// links; docs/radio.md, "NLoS evidence".) 300 draws each.
TEST(NlosDetector, FlagsTdlAFarMoreOftenThanTdlD) {
  const radio::RadioConfig radio = fr1();
  const auto ref = radio::prs_resource_elements(radio.prs, 101, 0);
  const double scs = radio.numerology.scs_hz();
  const UeReceiverConfig defaults;  // the shipped detector settings
  ToaEstimator est(radio, defaults.toa);
  const auto tdl_a = gnb_emulator::scaled_tdl(gnb_emulator::TdlProfile::A, 37e-9);
  const auto tdl_d =
      gnb_emulator::with_channel_k_factor(gnb_emulator::scaled_tdl(gnb_emulator::TdlProfile::D, 32e-9), 7.0);
  std::mt19937_64 rng(38901);
  std::uniform_real_distribution<double> range(900.0, 1150.0);
  const int n = 300;
  for (const auto& [snr_a_db, snr_d_db] : {std::pair{45.0, 45.0}}) {
    int flagged[2] = {0, 0};
    std::vector<double> spread[2], kurt[2];
    for (int p = 0; p < 2; ++p)
      for (int i = 0; i < n; ++i) {
        const double tau = range(rng) / radio::kSpeedOfLight_mps;
        const auto y = radio::test::multipath(
            ref, scs, draw(p == 0 ? tdl_a : tdl_d, tau, p == 0 ? snr_a_db : snr_d_db, ref.size(), rng), rng);
        const ToaEstimate e = est.estimate(y, ref, tau + 20e-9);
        ASSERT_TRUE(e.ok);
        const double s = nlos_score(e.evidence, e.snr_out_db, defaults.nlos);
        ASSERT_TRUE(std::isfinite(s));
        flagged[p] += s >= defaults.nlos.flag_threshold;
        spread[p].push_back(e.evidence.rms_delay_spread_s);
        kurt[p].push_back(e.evidence.kurtosis);
      }
    const auto median = [](std::vector<double> v) {
      std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
      return v[v.size() / 2];
    };
    const double pa = static_cast<double>(flagged[0]) / n, pd = static_cast<double>(flagged[1]) / n;
    std::printf(
        "SNR_out %.0f / %.0f dB: flagged TDL-A %.3f, TDL-D %.3f; median rms delay spread %.1f / %.1f ns, kurtosis "
        "%.1f / %.1f\n",
        snr_a_db, snr_d_db, pa, pd, 1e9 * median(spread[0]), 1e9 * median(spread[1]), median(kurt[0]), median(kurt[1]));
    // The band: the binomial σ of each rate is < 0.029 at n = 300; the
    // detection rate must be at least 0.5 above the false-alarm rate.
    EXPECT_GT(pa - pd, 0.5) << snr_a_db << " / " << snr_d_db;
    EXPECT_GT(median(spread[0]), 2.0 * median(spread[1])) << snr_a_db << " / " << snr_d_db;
    EXPECT_LT(median(kurt[0]), median(kurt[1])) << snr_a_db << " / " << snr_d_db;
  }
}
