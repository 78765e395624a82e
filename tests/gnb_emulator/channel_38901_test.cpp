// The emulator's TR 38.901 world (docs/radio.md, "A TR 38.901 world"): each
// model against its own definition, by a statistic over many draws inside its
// confidence band. Runs on the paper_fr1 scenario with a `channel:` overlay.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <vector>

#include "nr5g/common/scenario.hpp"
#include "nr5g/gnb_emulator/gnb_emulator.hpp"
#include "nr5g/gnb_emulator/los_model.hpp"
#include "nr5g/gnb_emulator/tdl.hpp"
#include "nr5g/radio/large_scale.hpp"
#include "nr5g/radio/link_budget.hpp"
#include "nr5g/radio/path_loss.hpp"
#include "radio_test_util.hpp"

using namespace nr5g;
using namespace nr5g::gnb_emulator;

namespace {

struct World {
  radio::RadioConfig radio;
  std::vector<radio::CellConfig> cells;
  ChannelConfig channel;
  GnbEmulator make(uint64_t seed) const {
    ChannelConfig c = channel;
    c.seed = seed;
    return GnbEmulator(radio, cells, c);
  }
};

World world(const std::string& overlay) {
  const config::Node root = radio::test::scenario("paper_fr1.yaml").merged_with(config::Node::from_string(overlay));
  World w;
  w.radio = radio::parse_radio(root);
  w.cells = radio::parse_cells(root, w.radio);
  w.channel = parse_channel(root);
  return w;
}

const Eigen::Vector3d kGnb3(1000, 0, 25);  // cell index 2 of the paper layout

}  // namespace

TEST(Channel38901, OffByDefault) {
  const ChannelConfig c = parse_channel(radio::test::scenario("paper_fr1.yaml"));
  EXPECT_FALSE(c.los_state.enabled);
  EXPECT_EQ(c.multipath, MultipathModel::Taps);
  EXPECT_FALSE(c.rssi_fast_fading);
}

TEST(Channel38901, LosFractionFollowsTable7421) {
  // Over independent worlds (seeds), the LoS fraction at d2D is Pr_LoS(d2D)
  // of RMa: exp(−(d2D − 10)/1000). Binomial band 4σ plus 0.01 for the
  // sum-of-sinusoids marginal being only nearly Gaussian.
  const World w = world("channel: {mode: measurement, los_state: {enabled: true}}");
  const std::vector<double> d2d = {100.0, 400.0, 1000.0, 2000.0};
  std::vector<int> los(d2d.size(), 0);
  const int n = 2000;
  for (int s = 0; s < n; ++s) {
    GnbEmulator emu = w.make(100 + static_cast<uint64_t>(s));
    for (std::size_t j = 0; j < d2d.size(); ++j) {
      const auto o = emu.observe(2, 0, 0, {kGnb3.x() - d2d[j], 0.0, 1.0});
      ASSERT_TRUE(o);
      los[j] += o->truth.nlos ? 0 : 1;
    }
  }
  for (std::size_t j = 0; j < d2d.size(); ++j) {
    const double p = radio::rma_los_probability(d2d[j]);
    const double band = 4.0 * std::sqrt(p * (1 - p) / n) + 0.01;
    std::printf("  LoS fraction at d2D %6.0f m: %.4f (Pr_LoS %.4f, band ±%.4f)\n", d2d[j],
                static_cast<double>(los[j]) / n, p, band);
    EXPECT_NEAR(static_cast<double>(los[j]) / n, p, band) << "d2D " << d2d[j];
  }
}

TEST(Channel38901, LosStateCorrelationFollowsDistance) {
  // At d2D = 10 + 1000·ln 2 (Pr_LoS = 1/2) the indicator correlation of two
  // points Δ apart is (2/π)·asin(exp(−Δ/d_co)) for a Gaussian field thresholded
  // at its median; d_co = 60 m (RMa, Table 7.6.3.1-2).
  const World w = world("channel: {mode: measurement, los_state: {enabled: true}}");
  const double d = 10.0 + 1000.0 * std::log(2.0);
  const Eigen::Vector3d a(kGnb3.x() - d, 0.0, 1.0);
  const std::vector<double> sep = {0.5, 10.0, 60.0, 600.0};
  const int n = 3000;
  std::vector<double> sa(sep.size()), sb(sep.size()), sab(sep.size()), saa(sep.size()), sbb(sep.size());
  for (int s = 0; s < n; ++s) {
    GnbEmulator emu = w.make(7000 + static_cast<uint64_t>(s));
    const double ia = emu.observe(2, 0, 0, a)->truth.nlos ? 0.0 : 1.0;
    for (std::size_t j = 0; j < sep.size(); ++j) {
      const double ib = emu.observe(2, 0, 0, a + Eigen::Vector3d(0, sep[j], 0))->truth.nlos ? 0.0 : 1.0;
      sa[j] += ia;
      sb[j] += ib;
      sab[j] += ia * ib;
      saa[j] += ia * ia;
      sbb[j] += ib * ib;
    }
  }
  for (std::size_t j = 0; j < sep.size(); ++j) {
    const double ma = sa[j] / n, mb = sb[j] / n;
    const double corr = (sab[j] / n - ma * mb) / std::sqrt((saa[j] / n - ma * ma) * (sbb[j] / n - mb * mb));
    const double expected = 2.0 / M_PI * std::asin(std::exp(-sep[j] / 60.0));
    std::printf("  LoS-state correlation at %5.1f m: %.3f (model %.3f, band ±%.3f)\n", sep[j], corr, expected,
                4.0 / std::sqrt(n) + 0.02);
    EXPECT_NEAR(corr, expected, 4.0 / std::sqrt(n) + 0.02) << "separation " << sep[j];
  }
}

TEST(Channel38901, BarnBlocksARayThroughItOnly) {
  Blocker barn{-6, 6, -8, 8, -1e4, 6};
  // Through the walls, low: blocked. Beside it (y = 10 > 8): not. Above the
  // roof (towards a gNB high enough that the ray clears 6 m at the barn): not.
  EXPECT_TRUE(segment_hits_box({-20, 0, 1}, {1000, 0, 25}, barn));
  EXPECT_FALSE(segment_hits_box({-20, 10, 1}, {1000, 10, 25}, barn));
  EXPECT_FALSE(segment_hits_box({-20, 0, 1}, {1000, 0, 400}, barn));
  EXPECT_TRUE(segment_hits_box({0, 0, 1}, {-800, -800, 25}, barn));     // antenna inside the barn
  EXPECT_FALSE(segment_hits_box({-20, 0, 1}, {-800, -800, 25}, barn));  // facing away
  // The emulator reads the barn of the world (robot_sim's barn_x_m/barn_y_m,
  // defaults [-6, 6] x [-8, 8]) and makes a blocked link NLoS with its
  // consequences: the RMa NLoS path loss and a first-path excess delay.
  const World w = world("channel: {los_state: {enabled: true, stochastic: false, barn_height_m: 6}}");
  ASSERT_EQ(w.channel.los_state.blockers.size(), 1u);
  EXPECT_DOUBLE_EQ(w.channel.los_state.blockers[0].x_lo_m, -6.0);
  EXPECT_DOUBLE_EQ(w.channel.los_state.blockers[0].y_hi_m, 8.0);
  GnbEmulator emu = w.make(1);
  const Eigen::Vector3d west(-20, 0, 1);
  const auto blocked = emu.observe(2, 0, 0, west);  // gNB 3 east, behind the barn
  const auto clear = emu.observe(1, 0, 0, west);    // gNB 2 south-west
  const auto beside = emu.observe(2, 0, 0, {-20, 10, 1});
  ASSERT_TRUE(blocked && clear && beside);
  EXPECT_TRUE(blocked->truth.nlos);
  EXPECT_FALSE(clear->truth.nlos);
  EXPECT_FALSE(beside->truth.nlos);
  const double d2d = (west - kGnb3).head<2>().norm();
  EXPECT_NEAR(blocked->truth.path_loss_db, radio::rma_nlos_db(d2d, 25, 1, 3.5e9), 1e-9);
  const double excess = blocked->truth.toa_s - blocked->truth.sync_error_s - blocked->truth.range_m / 299792458.0;
  EXPECT_GT(excess, 0.0);
  EXPECT_NEAR(clear->truth.toa_s - clear->truth.sync_error_s, clear->truth.range_m / 299792458.0, 1e-15);
  // The excess is a property of the place, not of the epoch.
  const auto later = emu.observe(2, 50, 0, west);
  EXPECT_DOUBLE_EQ(later->truth.toa_s - later->truth.sync_error_s - later->truth.range_m / 299792458.0, excess);
}

TEST(Channel38901, NlosExcessDelayIsLogNormalWithTable756Stats) {
  // Every link NLoS (the antenna inside the barn): over worlds, log10 of the
  // first-path excess delay has the RMa NLoS lgDS mean −7.43 and σ 0.48.
  const World w =
      world("channel: {mode: measurement, los_state: {enabled: true, stochastic: false, barn_height_m: 6}}");
  const int n = 2000;
  double s1 = 0, s2 = 0;
  for (int s = 0; s < n; ++s) {
    GnbEmulator emu = w.make(300 + static_cast<uint64_t>(s));
    const auto o = emu.observe(2, 0, 0, {0, 0, 1});
    ASSERT_TRUE(o && o->truth.nlos);
    const double lg = std::log10(o->truth.toa_s - o->truth.sync_error_s - o->truth.range_m / 299792458.0);
    s1 += lg;
    s2 += lg * lg;
  }
  const double mean = s1 / n, sd = std::sqrt(s2 / n - mean * mean);
  std::printf("  NLoS excess lg: mean %.4f (−7.43), σ %.4f (0.48)\n", mean, sd);
  EXPECT_NEAR(mean, -7.43, 4 * 0.48 / std::sqrt(n) + 0.01);
  EXPECT_NEAR(sd, 0.48, 4 * 0.48 / std::sqrt(2.0 * n) + 0.01);
}

TEST(Tdl, ScaledProfilesHaveTheDelaySpreadAndK) {
  for (TdlProfile p : {TdlProfile::A, TdlProfile::B, TdlProfile::C, TdlProfile::D, TdlProfile::E}) {
    const auto taps = scaled_tdl(p, 100e-9);
    std::vector<double> d, w;
    double sum = 0;
    for (const auto& t : taps) {
      d.push_back(t.delay_s);
      w.push_back(t.power);
      sum += t.power;
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
    // The tables are normalised to rms DS 1 (TDL-D to 0.994).
    EXPECT_NEAR(rms_delay_spread_s(d, w), 100e-9, 1e-9) << to_string(p);
    EXPECT_EQ(taps.front().specular, tdl_has_los(p));
  }
  // K1 rescaled to 5 dB: specular over the Rayleigh tap at 0; DS kept.
  const auto taps = scaled_tdl(TdlProfile::D, 40e-9, 5.0);
  EXPECT_NEAR(10 * std::log10(taps[0].power / taps[1].power), 5.0, 1e-9);
  std::vector<double> d, w;
  for (const auto& t : taps) {
    d.push_back(t.delay_s);
    w.push_back(t.power);
  }
  EXPECT_NEAR(rms_delay_spread_s(d, w), 40e-9, 1e-15);
  EXPECT_NEAR(10 * std::log10(scaled_tdl(TdlProfile::E, 1e-9)[0].power / scaled_tdl(TdlProfile::E, 1e-9)[1].power),
              22.0, 1e-9);
}

TEST(Tdl, ChannelKFactorSetsTheSpecularShareAndKeepsTheDelaySpread) {
  // The rms DS kept is the input profile's (TDL-D's table: 0.994·DS).
  const auto in = scaled_tdl(TdlProfile::D, 50e-9);
  std::vector<double> d0, w0;
  for (const auto& t : in) {
    d0.push_back(t.delay_s);
    w0.push_back(t.power);
  }
  const auto taps = with_channel_k_factor(in, 7.0);
  std::vector<double> d, w;
  double rayleigh = 0;
  for (const auto& t : taps) {
    d.push_back(t.delay_s);
    w.push_back(t.power);
    if (!t.specular) rayleigh += t.power;
  }
  EXPECT_NEAR(10 * std::log10(taps[0].power / rayleigh), 7.0, 1e-9);
  EXPECT_NEAR(taps[0].power + rayleigh, 1.0, 1e-12);
  EXPECT_NEAR(rms_delay_spread_s(d, w), rms_delay_spread_s(d0, w0), 1e-15);
}

TEST(Channel38901, TableKFactorIsNormalWithTable756Stats) {
  // The specular tap's power is deterministic (only its phase is random): per
  // world, |a_0|²/SNR = K/(1 + K). Over worlds K_dB ~ N(7, 4²) (RMa LoS).
  const World w = world("channel: {mode: measurement, multipath: {model: tdl, tdl: {k_factor_from_table: true}}}");
  const int n = 2000;
  double s1 = 0, s2 = 0;
  for (int s = 0; s < n; ++s) {
    GnbEmulator emu = w.make(900 + static_cast<uint64_t>(s));
    const auto o = emu.observe(2, 0, 0, {20, 30, 1});
    ASSERT_TRUE(o && !o->truth.nlos);
    const double ps = std::norm(emu.last_taps().front().a) / radio::db_to_linear(o->truth.snr_re_db);
    const double k_db = 10 * std::log10(ps / (1 - ps));
    s1 += k_db;
    s2 += k_db * k_db;
  }
  const double mean = s1 / n, sd = std::sqrt(s2 / n - mean * mean);
  std::printf("  table K: mean %.3f dB (7), σ %.3f dB (4)\n", mean, sd);
  EXPECT_NEAR(mean, 7.0, 4 * 4.0 / std::sqrt(n) + 0.1);
  EXPECT_NEAR(sd, 4.0, 4 * 4.0 / std::sqrt(2.0 * n) + 0.1);
}

TEST(Channel38901, TdlRealisedDelaySpreadIsTheConfiguredOne) {
  // The emulator's drawn taps: the rms DS of their mean powers (over epochs)
  // is the configured DS; their mean total power the link budget's.
  for (const char* profile : {"tdl_d", "tdl_a"}) {
    const bool nlos = std::string(profile) == "tdl_a";
    const World w = world(std::string("channel: {mode: measurement, multipath: {model: tdl, tdl: {") +
                          (nlos ? "nlos_profile: " : "los_profile: ") + profile + ", delay_spread_ns: 80}}" +
                          (nlos ? ", los_state: {enabled: true, stochastic: false, barn_height_m: 6}" : "") + "}");
    GnbEmulator emu = w.make(5);
    const Eigen::Vector3d p = nlos ? Eigen::Vector3d(0, 0, 1) : Eigen::Vector3d(20, 30, 1);
    std::vector<double> mean_power, delay;
    const int n = 3000;
    double snr = 0;
    for (int e = 0; e < n; ++e) {
      const auto o = emu.observe(2, e, 0, p);
      ASSERT_TRUE(o);
      ASSERT_EQ(o->truth.nlos, nlos);
      snr = radio::db_to_linear(o->truth.snr_re_db);
      const auto& taps = emu.last_taps();
      if (mean_power.empty()) {
        mean_power.assign(taps.size(), 0.0);
        for (const auto& t : taps) delay.push_back(t.tau_s);
      }
      ASSERT_EQ(taps.size(), mean_power.size());
      for (std::size_t k = 0; k < taps.size(); ++k) mean_power[k] += std::norm(taps[k].a) / n;
    }
    double total = 0;
    for (double m : mean_power) total += m;
    // Rayleigh tap powers are exponential: the mean of n has relative σ 1/sqrt(n).
    EXPECT_NEAR(total / snr, 1.0, 4.0 / std::sqrt(n)) << profile;
    std::printf("  %s: mean power %.4f of the link budget, rms DS of the mean profile %.2f ns (80)\n", profile,
                total / snr, 1e9 * rms_delay_spread_s(delay, mean_power));
    EXPECT_NEAR(rms_delay_spread_s(delay, mean_power), 80e-9, 0.05 * 80e-9) << profile;
    EXPECT_EQ(mean_power.size(), nlos ? 23u : 14u);
  }
}

namespace {

// Mean and variance of the band-averaged power (1/K)·Σ_k |Σ_p a_p e^{−j2πkΔf τ_p}|²
// for a_1 specular (power P_s, any phase) plus independent Rayleigh taps
// (powers P_p): mean Σ P, variance Σ_pq |D_pq|² P_p P_q + 2 P_s Σ_q |D_1q|² P_q,
// with D_pq the band average of exp(−j2πkΔf(τ_p − τ_q)) (the moments of a
// Hermitian form of a circular Gaussian vector with a mean).
std::pair<double, double> band_power_moments(const std::vector<TdlTap>& taps, double scs_hz, int k_count) {
  const std::size_t n = taps.size();
  std::vector<std::vector<double>> d2(n, std::vector<double>(n, 0.0));
  for (std::size_t p = 0; p < n; ++p)
    for (std::size_t q = 0; q < n; ++q) {
      std::complex<double> s(0, 0);
      for (int k = 0; k < k_count; ++k)
        s += std::polar(1.0, -2 * M_PI * k * scs_hz * (taps[p].delay_s - taps[q].delay_s));
      d2[p][q] = std::norm(s / static_cast<double>(k_count));
    }
  double mean = 0, var = 0;
  for (std::size_t p = 0; p < n; ++p) {
    mean += taps[p].power;
    for (std::size_t q = 0; q < n; ++q) {
      const double pr = taps[p].specular ? 0.0 : taps[p].power, qr = taps[q].specular ? 0.0 : taps[q].power;
      var += d2[p][q] * pr * qr;
      if (taps[p].specular) var += 2.0 * taps[p].power * d2[p][q] * qr;
    }
  }
  return {mean, var};
}

}  // namespace

TEST(Channel38901, FastFadedRssiHasTheRayleighAndRiceanMoments) {
  // RSSI over the carrier from that epoch's taps: the linear signal power
  // over its mean has the moments of the faded profile (TDL-D: Ricean first
  // tap, K1 13.3 dB; TDL-A NLoS: all Rayleigh). Noise is subtracted exactly.
  for (const char* profile : {"tdl_d", "tdl_a"}) {
    const bool nlos = std::string(profile) == "tdl_a";
    const World w = world(std::string("channel: {mode: measurement, rssi_fast_fading: true, rssi_noise_db: 0, "
                                      "multipath: {model: tdl, tdl: {") +
                          (nlos ? "nlos_profile: " : "los_profile: ") + profile + ", delay_spread_ns: 30}}" +
                          (nlos ? ", los_state: {enabled: true, stochastic: false, barn_height_m: 6}" : "") + "}");
    GnbEmulator emu = w.make(11);
    const Eigen::Vector3d p = nlos ? Eigen::Vector3d(0, 0, 1) : Eigen::Vector3d(20, 30, 1);
    const int n = 20000;
    double s1 = 0, s2 = 0;
    radio::LinkBudget lb = w.radio.link;
    lb.tx_power_dbm = w.cells[2].tx_power_dbm;
    lb.tx_antenna_gain_dbi = w.cells[2].antenna_gain_dbi;
    double rx_mw = 0, noise_mw = 0;
    for (int e = 0; e < n; ++e) {
      const auto o = emu.observe(2, e, 0, p);
      ASSERT_TRUE(o);
      if (e == 0) {
        const auto link = radio::evaluate_link(lb, o->truth.path_loss_db, w.radio.numerology,
                                               radio::prs_re_count(w.radio.prs), o->truth.shadow_db);
        rx_mw = radio::db_to_linear(link.rx_power_dbm);
        noise_mw = radio::db_to_linear(link.noise_power_dbm);
      }
      const double x = (radio::db_to_linear(o->rssi_dbm) - noise_mw) / rx_mw;
      s1 += x;
      s2 += x * x;
    }
    const double mean = s1 / n, var = s2 / n - mean * mean;
    const auto [m_model, v_model] = band_power_moments(scaled_tdl(nlos ? TdlProfile::A : TdlProfile::D, 30e-9),
                                                       w.radio.numerology.scs_hz(), w.radio.numerology.n_subcarriers());
    // Bands: the mean's σ is sqrt(var/n); the variance's ~ var·sqrt(2/n)·(kurtosis slack 2).
    std::printf("  %s faded RSSI / mean: mean %.4f (model %.4f), variance %.4f (model %.4f)\n", profile, mean, m_model,
                var, v_model);
    EXPECT_NEAR(mean, m_model, 4.0 * std::sqrt(v_model / n)) << profile;
    EXPECT_NEAR(var, v_model, 4.0 * 2.0 * v_model * std::sqrt(2.0 / n)) << profile;
    if (!nlos) {
      // The Ricean first tap alone: (1 + 2K)/(1 + K)² of its power² (K = 13.3 dB).
      const double k = std::pow(10.0, 1.33);
      EXPECT_LT(var, 1.2 * (1 + 2 * k) / ((1 + k) * (1 + k)));
    }
  }
}

TEST(Channel38901, FastFadingOffKeepsTheMeanRssi) {
  const World w =
      world("channel: {mode: measurement, rssi_noise_db: 0, multipath: {model: tdl, tdl: {delay_spread_ns: 30}}}");
  GnbEmulator emu = w.make(3);
  const auto a = emu.observe(2, 0, 0, {20, 30, 1}), b = emu.observe(2, 1, 0, {20, 30, 1});
  EXPECT_DOUBLE_EQ(a->rssi_dbm, b->rssi_dbm);
}

TEST(Channel38901, ConfigErrorsNameTheKey) {
  auto error_of = [](const std::string& overlay) -> std::string {
    try {
      world(overlay);
    } catch (const config::ConfigError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error_of("channel: {environment: umi}").find("channel.environment"), std::string::npos);
  EXPECT_NE(error_of("channel: {los_state: {correlation_m: -3}}").find("channel.los_state.correlation_m"),
            std::string::npos);
  EXPECT_NE(error_of("channel: {multipath: {model: tdl, tdl: {nlos_profile: tdl_d}}}")
                .find("channel.multipath.tdl.nlos_profile"),
            std::string::npos);
  EXPECT_NE(error_of("channel: {multipath: {model: cdl}}").find("channel.multipath.model"), std::string::npos);
  EXPECT_NE(error_of("channel: {los_state: {blockers: [{x_m: [5, -5], y_m: [0, 1], height_m: 3}]}}")
                .find("channel.los_state.blockers[0].x_m"),
            std::string::npos);
  EXPECT_NE(
      error_of("channel: {los_state: {excess_delay: {lg_sigma: 9}}}").find("channel.los_state.excess_delay.lg_sigma"),
      std::string::npos);
}

TEST(Channel38901, OverlayScenarioDrivesThroughTheBarn) {
  // The test overlay (field_fr1 in the RMa world) in waveform mode along a
  // line through the barn: inside it every link is NLoS; the REs are there.
  const config::Node root = load_scenario(NR5G_TEST_DIR "/rma_38901_fr1.yaml", "default").root;
  const radio::RadioConfig radio = radio::parse_radio(root);
  GnbEmulator emu(radio, radio::parse_cells(root, radio), parse_channel(root));
  int nlos = 0, total = 0;
  for (int e = 0; e < 60; ++e) {
    const Eigen::Vector3d p(-30.0 + e, 0.0, 1.0);
    for (const auto& o : emu.epoch(e, e * emu.epoch_period_ns(), p)) {
      EXPECT_EQ(o.res.size(), 1584u);
      EXPECT_TRUE(std::isfinite(o.rssi_dbm));
      if (std::abs(p.x()) <= 6.0) {
        EXPECT_TRUE(o.truth.nlos) << "gNB " << o.gnb_id << " at x " << p.x();
      }
      nlos += o.truth.nlos ? 1 : 0;
      ++total;
    }
  }
  EXPECT_EQ(total, 300);
  EXPECT_GT(nlos, 13 * 5);  // at least the 13 epochs inside the barn
}

TEST(Channel38901, BarnDiffractsWhenAsked) {
  // ITU-R P.526-15 eq. 31: J(0) = 6.03 dB, J(1) = 13.93 dB, 0 below −0.78.
  EXPECT_NEAR(knife_edge_loss_db(0.0), 6.9 + 20 * std::log10(std::sqrt(1.01) - 0.1), 1e-12);
  EXPECT_NEAR(knife_edge_loss_db(1.0), 13.93, 0.01);
  EXPECT_DOUBLE_EQ(knife_edge_loss_db(-1.0), 0.0);
  // West of the barn towards gNB 3 (1000, 0, 25): the roof edge at x = −6,
  // 14.0 m from the antenna, obstructs h = 6 − (1 + 24·14/1020) = 4.671 m; the
  // sides (8 m off the ray) obstruct more, so the roof is the path.
  const Eigen::Vector3d a(-20, 0, 1), b(1000, 0, 25);
  const Blocker barn{-6, 6, -8, 8, -1e4, 6};
  const double lambda = 299792458.0 / 3.5e9, t = 14.0 / 1020.0, l = (b - a).norm();
  const double h = 6.0 - (1.0 + 24.0 * t), d1 = t * l, d2 = (1 - t) * l;
  const double v = h * std::sqrt(2 * (d1 + d2) / (lambda * d1 * d2));
  const Diffraction d = knife_edge(a, b, barn, lambda);
  EXPECT_NEAR(d.loss_db, knife_edge_loss_db(v), 1e-9);
  EXPECT_NEAR(d.excess_m, std::hypot(d1, h) + std::hypot(d2, h) - d1 - d2, 1e-9);
  std::printf("  barn roof: v %.3f, loss %.2f dB, excess %.3f m\n", v, d.loss_db, d.excess_m);
  // A corner clipped by the ray: the side is the better path.
  const Eigen::Vector3d a2(-20, 7.5, 1), b2(1000, 7.5, 25);
  const double side_v = 0.5 * std::sqrt(2 * (d1 + d2) / (lambda * d1 * d2));
  EXPECT_NEAR(knife_edge(a2, b2, barn, lambda).loss_db, knife_edge_loss_db(side_v), 0.01);
  // In the emulator: NLoS in the truth, the LoS path loss plus J, the excess
  // path as delay; inside the barn the statistical NLoS as before.
  const World w =
      world("channel: {los_state: {enabled: true, stochastic: false, barn_height_m: 6, blockers_diffract: true}}");
  GnbEmulator emu = w.make(1);
  const auto o = emu.observe(2, 0, 0, a);
  ASSERT_TRUE(o);
  EXPECT_TRUE(o->truth.nlos);
  EXPECT_NEAR(o->truth.path_loss_db, radio::uma_los_eq13_db(l, 3.5e9), 1e-9);  // paper_fr1's LoS model
  EXPECT_NEAR(o->truth.toa_s - o->truth.sync_error_s - l / 299792458.0, d.excess_m / 299792458.0, 1e-15);
  const double snr_los = emu.observe(2, 0, 0, {-20, 30, 1})->truth.snr_re_db;  // clear, nearly the same range
  EXPECT_NEAR(snr_los - o->truth.snr_re_db, d.loss_db, 0.05);
  const auto inside = emu.observe(2, 0, 0, {0, 0, 1});
  EXPECT_TRUE(inside->truth.nlos);
  EXPECT_GT(inside->truth.path_loss_db, radio::uma_los_eq13_db(inside->truth.range_m, 3.5e9) + 20.0);  // RMa NLoS
}
