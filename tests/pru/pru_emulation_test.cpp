// The PRU in gnb_emulator's core: the same world as the UE's (sync error,
// Tx TEG), its own Rx TEG, clock and draws, and no change to the UE's world.
#include <cstring>

#include <gtest/gtest.h>

#include "nr5g/gnb_emulator/gnb_node.hpp"
#include "pru_world.hpp"

using namespace nr5g;

namespace {

std::vector<gnb_emulator::NetworkEpoch> drive(const pipeline::RunConfig& run, bool with_pru, int epochs) {
  std::vector<gnb_emulator::NetworkEpoch> out;
  gnb_emulator::GnbNode::Sink sink;
  sink.epoch = [&](const gnb_emulator::NetworkEpoch& e) { out.push_back(e); };
  gnb_emulator::GnbNode node(run.radio, run.cells, run.channel, run.scenario.p_AinB, sink,
                             with_pru ? run.pru_site() : std::nullopt);
  const int64_t period = node.epoch_period_ns();
  for (int k = 0; k <= epochs; ++k)
    node.ground_truth({k * period, Eigen::Vector3d(0.5 * k, 10.0, 0.0), Eigen::Quaterniond::Identity()});
  return out;
}

}  // namespace

TEST(PruEmulation, SharesSyncAndTxTegHasItsOwnRxTegAndClock) {
  const auto run = pru::test::world("pru: {every_n_epochs: 2}", false);
  const auto epochs = drive(run, true, 8);
  int compared = 0;
  double rx_diff = NAN;
  for (const auto& e : epochs) {
    if (e.pose.epoch_index % 2 != 0) {
      EXPECT_TRUE(e.pru_observations.empty());
      continue;
    }
    ASSERT_EQ(e.pru_observations.size(), e.observations.size());
    for (std::size_t i = 0; i < e.observations.size(); ++i) {
      const auto& u = e.observations[i];
      const auto& p = e.pru_observations[i];
      ASSERT_EQ(u.gnb_id, p.gnb_id);
      EXPECT_EQ(u.stamp_ns, p.stamp_ns);
      EXPECT_EQ(u.truth.sync_error_s, p.truth.sync_error_s) << "the same sync error at the same slot";
      // teg = Tx TEG (shared) + Rx TEG (each its own): the difference is one constant.
      const double d = p.truth.teg_s - u.truth.teg_s;
      if (std::isnan(rx_diff)) rx_diff = d;
      EXPECT_NEAR(d, rx_diff, 1e-18);
      EXPECT_NE(p.truth.ue_clock_s, u.truth.ue_clock_s) << "its own clock";
      EXPECT_NE(std::memcmp(p.res.data(), u.res.data(), 8 * sizeof(float)), 0) << "its own draws";
      ++compared;
    }
  }
  EXPECT_GE(compared, 20);
  EXPECT_GT(std::abs(rx_diff), 1e-12) << "its own Rx TEG";
}

TEST(PruEmulation, TheUesWorldIsUnchangedByThePru) {
  const auto run = pru::test::world("", false);
  const auto a = drive(run, false, 30);
  const auto b = drive(run, true, 30);
  ASSERT_EQ(a.size(), b.size());
  std::size_t pru_epochs = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].observations.size(), b[k].observations.size());
    pru_epochs += !b[k].pru_observations.empty();
    for (std::size_t i = 0; i < a[k].observations.size(); ++i) {
      const auto& x = a[k].observations[i];
      const auto& y = b[k].observations[i];
      ASSERT_EQ(x.res.size(), y.res.size());
      EXPECT_EQ(std::memcmp(x.res.data(), y.res.data(), x.res.size() * sizeof(x.res[0])), 0) << k << " " << i;
      EXPECT_EQ(x.rssi_dbm, y.rssi_dbm);
      EXPECT_EQ(x.truth.toa_s, y.truth.toa_s);
    }
  }
  EXPECT_EQ(pru_epochs, 2u) << "epochs 0 and 25";
}

TEST(PruEmulation, ThePruTrulyStandsOffItsSurveyedPoint) {
  const auto run = pru::test::world("channel: {pru: {survey_error: {horizontal_sigma_m: 1.0}}}");
  gnb_emulator::GnbNode node(run.radio, run.cells, run.channel, run.scenario.p_AinB, {}, run.pru_site());
  const Eigen::Vector3d off = node.pru_true_position() - run.pru.surveyed_position_m;
  EXPECT_GT(off.head<2>().norm(), 1e-3);
  EXPECT_LT(off.head<2>().norm(), 6.0);
}

TEST(PruEmulation, ThePruNeedsTheUesEpochFirst) {
  const auto run = pru::test::world();
  gnb_emulator::GnbEmulator emu(run.radio, run.cells, run.channel);
  EXPECT_THROW(emu.pru_epoch(0, 0), std::logic_error);  // no PRU deployed
  emu.add_pru(900, run.pru.surveyed_position_m);
  EXPECT_THROW(emu.pru_epoch(0, 0), std::logic_error);  // the UE's epoch 0 not emulated
  emu.epoch(0, 0, {0, 0, 1});
  EXPECT_EQ(emu.pru_epoch(0, 0).size(), run.cells.size());
}

TEST(PruEmulation, ItsFadingIsItsOwnDraw) {
  // The clean world's first path takes a uniform phase from the per-(epoch,
  // gNB, receiver) stream: the PRU's must not be the UE's.
  const auto run = pru::test::world();
  gnb_emulator::GnbEmulator emu(run.radio, run.cells, run.channel);
  emu.add_pru(run.pru.id, run.pru.surveyed_position_m);
  int differ = 0;
  for (int64_t k = 0; k < 4; ++k) {
    emu.epoch(k, k * emu.epoch_period_ns(), {0, 0, 1});
    const double ue = std::arg(emu.last_taps().at(0).a);  // the last gNB's
    emu.pru_epoch(k, k * emu.epoch_period_ns());
    differ += std::abs(std::arg(emu.last_taps().at(0).a) - ue) > 1e-9;
  }
  EXPECT_EQ(differ, 4);
}
