// gNB emulator: muting, outages, NLoS zones, link budget, shadowing statistics.
#include <gtest/gtest.h>

#include <set>

#include "nr5g/gnb_emulator/gnb_emulator.hpp"
#include "nr5g/radio/bounds.hpp"
#include "radio_test_util.hpp"

using namespace nr5g;
using namespace nr5g::gnb_emulator;

namespace {

GnbEmulator make(const std::string& file) {
  const config::Node root = radio::test::scenario(file);
  const radio::RadioConfig radio = radio::parse_radio(root);
  return GnbEmulator(radio, radio::parse_cells(root, radio), parse_channel(root));
}

}  // namespace

TEST(GnbEmulator, EachGnbInItsOwnSlot) {
  GnbEmulator emu = make("paper_fr1.yaml");
  const auto obs = emu.epoch(0, 0, {0, 0, 1});
  ASSERT_EQ(obs.size(), 5u);
  std::set<int64_t> stamps;
  for (const auto& o : obs) {
    stamps.insert(o.stamp_ns);
    EXPECT_EQ(o.res.size(), 1584u);
  }
  EXPECT_EQ(stamps.size(), 5u);
  EXPECT_EQ(obs[1].stamp_ns - obs[0].stamp_ns, 250'000);  // one 60 kHz slot
}

TEST(GnbEmulator, TruthFollowsGeometryAndLinkBudget) {
  GnbEmulator emu = make("paper_fr1.yaml");
  const Eigen::Vector3d p(10, -20, 1);
  const auto o = emu.observe(2, 0, 0, p);  // gNB 3 at (1000, 0, 25)
  ASSERT_TRUE(o);
  const double d = (p - Eigen::Vector3d(1000, 0, 25)).norm();
  EXPECT_NEAR(o->truth.range_m, d, 1e-9);
  EXPECT_NEAR(o->truth.toa_s, d / radio::kSpeedOfLight_mps, 1e-15);
  EXPECT_NEAR(o->truth.path_loss_db, radio::uma_los_eq13_db(d, 3.5e9), 1e-9);
  const double snr_re = 46 + 15 + 0 - o->truth.path_loss_db - (-174 + 10 * std::log10(95.04e6) + 7);
  EXPECT_NEAR(o->truth.snr_re_db, snr_re, 1e-9);
  // The REs carry that SNR: mean |Y|² = SNR + 1 (noise variance 1 per RE).
  double e = 0;
  for (const auto& y : o->res) e += std::norm(std::complex<double>(y.real(), y.imag()));
  EXPECT_NEAR(10 * std::log10(e / 1584.0 - 1.0), snr_re, 0.1);
  // RSSI: received power over the carrier (noise 2 dB stated).
  EXPECT_NEAR(o->rssi_dbm, 46 + 15 - o->truth.path_loss_db, 8.0);
}

TEST(GnbEmulator, OutageSilencesEveryGnb) {
  GnbEmulator emu = make("field_fr1.yaml");
  EXPECT_EQ(emu.epoch(0, 119'000'000'000, {20, 0, 1}).size(), 5u);
  EXPECT_EQ(emu.epoch(1, 125'000'000'000, {20, 0, 1}).size(), 0u);
  EXPECT_EQ(emu.epoch(2, 151'000'000'000, {20, 0, 1}).size(), 5u);
}

TEST(GnbEmulator, NlosZoneAddsExcessDelayAndLoss) {
  GnbEmulator emu = make("field_fr1.yaml");
  const auto in = emu.observe(0, 0, 0, {0, 0, 1});     // gNB 1 listed in the barn zone
  const auto other = emu.observe(1, 0, 0, {0, 0, 1});  // gNB 2 not listed
  ASSERT_TRUE(in && other);
  EXPECT_TRUE(in->truth.nlos);
  EXPECT_FALSE(other->truth.nlos);
  const double geometric = in->truth.range_m / radio::kSpeedOfLight_mps;
  EXPECT_NEAR(in->truth.toa_s - in->truth.sync_error_s - geometric, 12e-9, 1e-15);
}

TEST(GnbEmulator, MeasurementModeDrawsToaWithTheBound) {
  const config::Node root =
      radio::test::scenario("paper_fr1.yaml").merged_with(config::Node::from_string("channel: {mode: measurement}"));
  const radio::RadioConfig radio = radio::parse_radio(root);
  GnbEmulator emu(radio, radio::parse_cells(root, radio), parse_channel(root));
  const auto o = emu.observe(0, 3, 0, {0, 0, 1});
  ASSERT_TRUE(o);
  EXPECT_EQ(o->kind, radio::ObservationKind::Measurement);
  EXPECT_TRUE(o->res.empty());
  EXPECT_NEAR(o->toa_sigma_s * radio::kSpeedOfLight_mps, o->truth.range_crlb_m, 1e-12);
  EXPECT_LT(std::abs(o->toa_s - o->truth.toa_s), 6.0 * o->toa_sigma_s);
}

TEST(GnbEmulator, SameSeedSameSignal) {
  GnbEmulator a = make("field_fr2.yaml"), b = make("field_fr2.yaml");
  const auto oa = a.observe(3, 7, 7 * a.epoch_period_ns(), {3, 4, 1});
  const auto ob = b.observe(3, 7, 7 * b.epoch_period_ns(), {3, 4, 1});
  ASSERT_TRUE(oa && ob);
  EXPECT_EQ(oa->res, ob->res);
  EXPECT_EQ(oa->rssi_dbm, ob->rssi_dbm);
}

TEST(ShadowField, HasStatedSigmaAndExponentialCorrelation) {
  // Ensemble over fields: variance σ², correlation exp(−d/d_corr).
  const double sigma = 4.0, dc = 37.0;
  double s00 = 0, s01 = 0, s02 = 0;
  const int n = 3000;
  for (int i = 0; i < n; ++i) {
    const ShadowField f(sigma, dc, 64, 1000 + static_cast<uint64_t>(i));
    const double a = f.at(3, 4), b = f.at(3 + dc, 4), c = f.at(3, 4 + 3 * dc);
    s00 += a * a;
    s01 += a * b;
    s02 += a * c;
  }
  EXPECT_NEAR(std::sqrt(s00 / n), sigma, 0.1 * sigma);
  EXPECT_NEAR(s01 / s00, std::exp(-1.0), 0.07);
  EXPECT_NEAR(s02 / s00, std::exp(-3.0), 0.07);
}
