// ue_receiver applying a PRU's corrections: the table (stale, NaN, unknown
// gNB, absurd stamps refused with a named reason; σ as documented) and the
// receiver node (corrected ranges marked in nr5g/ue_measurements).
#include <cmath>

#include <gtest/gtest.h>

#include "nr5g/gnb_emulator/gnb_emulator.hpp"
#include "nr5g/ue_receiver/pru_corrections.hpp"
#include "nr5g/ue_receiver/receiver_node.hpp"
#include "pru_world.hpp"

using namespace nr5g;
using ue_receiver::PruCorrectionTable;
using ue_receiver::PruRefusal;

namespace {

radio::PruCorrections set_of(int64_t stamp, std::vector<radio::GnbCorrection> g) {
  radio::PruCorrections c;
  c.pru_id = 900;
  c.stamp_ns = stamp;
  c.p_surveyed = Eigen::Vector3d(0, 0, 7.5);
  c.gnbs = std::move(g);
  return c;
}

ue_receiver::RangeResult range(uint32_t id, double r, double sigma) {
  ue_receiver::RangeResult x;
  x.gnb_id = id;
  x.range_m = r;
  x.sigma_m = sigma;
  return x;
}

bool known(uint32_t id) { return id >= 1 && id <= 5; }

}  // namespace

TEST(PruCorrectionTable, AppliesTheCorrectionWithItsVarianceAgeAndDecorrelation) {
  ue_receiver::PruCorrectionConfig cfg;
  cfg.enabled = true;
  cfg.age_sigma_m_per_sqrt_s = 0.1;
  cfg.decorrelation_sigma_m = 0.05;
  cfg.decorrelation_sigma_per_100m = 0.2;
  PruCorrectionTable t(cfg);
  EXPECT_TRUE(t.update(set_of(1'000'000'000, {{2, 0.7, 0.1, 1'000'000'000, 12}}), 1'000'000'000, known).empty());
  auto r = range(2, 1000.0, 0.3);
  // 2 s old, the UE 50 m from the PRU.
  EXPECT_EQ(t.apply(r, 3'000'000'000, Eigen::Vector3d(30, 40, 7.5)), PruRefusal::None);
  EXPECT_TRUE(r.pru_corrected);
  EXPECT_DOUBLE_EQ(r.pru_correction_m, 0.7);
  EXPECT_DOUBLE_EQ(r.range_m, 999.3);
  const double dec2 = 0.05 * 0.05 + 0.1 * 0.1;  // (0.2 per 100 m × 50 m)²
  EXPECT_NEAR(r.sigma_m, std::sqrt(0.09 + 0.01 + 0.01 * 2.0 + dec2), 1e-12);
  EXPECT_GT(t.decorrelation_sigma_m(100.0), t.decorrelation_sigma_m(10.0));
  // A gNB without a correction: unchanged, not marked.
  auto other = range(3, 800.0, 0.3);
  EXPECT_EQ(t.apply(other, 3'000'000'000, Eigen::Vector3d::Zero()), PruRefusal::None);
  EXPECT_FALSE(other.pru_corrected);
  EXPECT_EQ(other.range_m, 800.0);
  EXPECT_EQ(t.applied(), 1u);
}

TEST(PruCorrectionTable, StaleCorrectionsAreRefused) {
  ue_receiver::PruCorrectionConfig cfg;
  cfg.enabled = true;
  cfg.max_age_ns = 3'000'000'000;
  PruCorrectionTable t(cfg);
  t.update(set_of(0, {{1, 0.5, 0.1, 0, 3}}), -1, known);
  auto ok = range(1, 100.0, 0.3);
  EXPECT_EQ(t.apply(ok, 3'000'000'000, Eigen::Vector3d::Zero()), PruRefusal::None);
  EXPECT_TRUE(ok.pru_corrected);
  auto old = range(1, 100.0, 0.3);
  EXPECT_EQ(t.apply(old, 3'000'000'001, Eigen::Vector3d::Zero()), PruRefusal::Stale);
  EXPECT_FALSE(old.pru_corrected);
  EXPECT_EQ(old.range_m, 100.0);
  EXPECT_EQ(t.refusals()[static_cast<std::size_t>(PruRefusal::Stale)], 1u);
  EXPECT_STREQ(ue_receiver::to_string(PruRefusal::Stale), "stale");
}

TEST(PruCorrectionTable, BadInputIsRefusedWithANamedReason) {
  ue_receiver::PruCorrectionConfig cfg;
  cfg.enabled = true;
  PruCorrectionTable t(cfg);
  const int64_t now = 10'000'000'000;
  const auto refused = t.update(set_of(now, {{1, std::nan(""), 0.1, now, 1},
                                             {2, 0.3, std::numeric_limits<double>::infinity(), now, 1},
                                             {3, 0.3, 0.0, now, 1},
                                             {42, 0.3, 0.1, now, 1},
                                             {4, 0.3, 0.1, now + 3'600'000'000'000, 1},
                                             {5, 0.3, 0.1, -5, 1},
                                             {1, 500.0, 0.1, now, 1},
                                             {2, -0.4, 0.1, now, 7}}),
                                now, known);
  ASSERT_EQ(refused.size(), 7u);
  const PruRefusal want[] = {PruRefusal::NonFinite, PruRefusal::NonFinite, PruRefusal::BadSigma, PruRefusal::UnknownGnb,
                             PruRefusal::Future,    PruRefusal::Future,    PruRefusal::TooLarge};
  for (std::size_t i = 0; i < refused.size(); ++i) EXPECT_EQ(refused[i].why, want[i]) << i;
  EXPECT_EQ(refused[3].gnb_id, 42u);
  // The one good correction is kept; a NaN surveyed position refuses the set.
  auto r = range(2, 100.0, 0.3);
  EXPECT_EQ(t.apply(r, now, Eigen::Vector3d::Zero()), PruRefusal::None);
  EXPECT_DOUBLE_EQ(r.range_m, 100.4);
  auto bad = set_of(now, {{1, 0.1, 0.1, now, 1}});
  bad.p_surveyed.x() = std::nan("");
  const auto b = t.update(bad, now, known);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].why, PruRefusal::NonFinite);
  EXPECT_STREQ(ue_receiver::to_string(PruRefusal::UnknownGnb), "unknown_gnb");
}

TEST(PruCorrectionTable, NeedsTdoaAndStrictKeys) {
  EXPECT_THROW(pru::test::world("ue_receiver: {multilateration: {mode: toa}}"), config::ConfigError);
  EXPECT_THROW(pru::test::world("ue_receiver: {pru_corrections: {max_age: 3}}"), config::ConfigError);
  try {
    pru::test::world("ue_receiver: {multilateration: {mode: toa}}");
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("ue_receiver.pru_corrections.enabled"), std::string::npos) << e.what();
  }
}

// The receiver node: corrections received, the next epoch's ranges corrected
// and marked (MEAS_PRU_CORRECTED, the applied correction), the fix made from
// them; nothing changes with the corrections disabled.
TEST(ReceiverNodePru, CorrectedRangesAreMarkedInTheMeasurements) {
  auto run = pru::test::world("channel: {mode: measurement}");
  gnb_emulator::GnbEmulator emu(run.radio, run.cells, run.channel);
  auto drive = [&](bool enabled, bool send) {
    auto cfg = run.rx;
    cfg.pru.enabled = enabled;
    std::vector<ue_receiver::ReceiverEpoch> out;
    ue_receiver::ReceiverNode::Sink sink;
    sink.epoch = [&](const ue_receiver::ReceiverEpoch& e) { out.push_back(e); };
    ue_receiver::ReceiverNode node(run.radio, cfg, emu.epoch_period_ns(), true, sink);
    for (const auto& c : run.cells) node.cell(c, static_cast<uint32_t>(run.cells.size()));
    gnb_emulator::GnbEmulator world(run.radio, run.cells, run.channel);
    for (int64_t k = 0; k < 3; ++k) {
      for (const auto& o : world.epoch(k, k * world.epoch_period_ns(), {10, 0, 1})) node.prs(o);
      node.close_through(k);
      if (k == 0 && send)
        node.pru_corrections(set_of(0, {{1, 0.6, 0.1, 0, 5}, {3, -0.2, 0.1, 0, 5}, {4, 0.1, 0.1, 0, 5}}));
    }
    return out;
  };
  const auto plain = drive(false, true);
  const auto corrected = drive(true, true);
  ASSERT_EQ(plain.size(), 3u);
  ASSERT_EQ(corrected.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k)
    for (std::size_t i = 0; i < plain[k].measurements.gnbs.size(); ++i) {
      const auto& a = plain[k].measurements.gnbs[i];
      const auto& b = corrected[k].measurements.gnbs[i];
      EXPECT_FALSE(a.flags & radio::kMeasPruCorrected);
      const bool want = k > 0 && (b.gnb_id == 1 || b.gnb_id == 3 || b.gnb_id == 4);
      EXPECT_EQ(static_cast<bool>(b.flags & radio::kMeasPruCorrected), want) << k << " gNB " << b.gnb_id;
      if (want) {
        EXPECT_DOUBLE_EQ(b.range_m, a.range_m - b.pru_correction_m);
        EXPECT_GT(b.range_sigma_m, a.range_sigma_m);
        EXPECT_DOUBLE_EQ(b.pru_correction_m, b.gnb_id == 1 ? 0.6 : b.gnb_id == 3 ? -0.2 : 0.1);
      } else {
        EXPECT_EQ(b.range_m, a.range_m);
        EXPECT_TRUE(std::isnan(b.pru_correction_m));
      }
    }
  EXPECT_NE(plain[2].result.fix.p_UinW.x(), corrected[2].result.fix.p_UinW.x()) << "the fix used them";
}
