// The network's timing errors (timing_errors.hpp): the UE clock against its
// own two-state model (stationary σ, the autocovariance after a second of
// epoch steps), the TEGs and the UE clock in the delay exactly, each gNB at
// its own slot's antenna position, the surveyed cell positions. Statistics
// over many seeds, within 4σ of their sampling error.
#include <gtest/gtest.h>

#include <cmath>

#include "nr5g/gnb_emulator/epoch_scheduler.hpp"
#include "nr5g/gnb_emulator/gnb_emulator.hpp"
#include "nr5g/gnb_emulator/gnb_node.hpp"
#include "nr5g/gnb_emulator/timing_errors.hpp"
#include "radio_test_util.hpp"

using namespace nr5g;
using gnb_emulator::UeClock;
using gnb_emulator::UeClockConfig;

namespace {

UeClockConfig clock_cfg() {
  UeClockConfig c;
  c.offset_sigma_ns = 100.0;
  c.frequency_sigma_ppb = 50.0;
  c.frequency_time_constant_s = 5.0;
  c.tracking_time_constant_s = 1.0;
  return c;
}

/// Sample variance and the 4σ band of a variance estimate from n Gaussian draws.
struct Var {
  double v = 0.0, band = 0.0;
};
Var variance(const std::vector<double>& x) {
  double m = 0.0, s = 0.0;
  for (double v : x) m += v;
  m /= static_cast<double>(x.size());
  for (double v : x) s += (v - m) * (v - m);
  Var r;
  r.v = s / static_cast<double>(x.size() - 1);
  r.band = 4.0 * std::sqrt(2.0 / static_cast<double>(x.size()));  // relative
  return r;
}

radio::RadioConfig fr1() { return radio::parse_radio(radio::test::scenario("paper_fr1.yaml")); }

gnb_emulator::ChannelConfig measurement_channel() {
  gnb_emulator::ChannelConfig ch;
  ch.mode = gnb_emulator::EmulationMode::Measurement;
  ch.seed = 7;
  return ch;
}

}  // namespace

TEST(UeClock, StationarySpreadMatchesTheModel) {
  const UeClockConfig cfg = clock_cfg();
  const int n = 3000;
  std::vector<double> x, f, b0;
  for (int s = 0; s < n; ++s) {
    UeClock c(cfg, 1000 + static_cast<uint64_t>(s));
    c.advance(0);
    c.advance(3'000'000'000);  // one 3 s step: still stationary
    x.push_back(c.offset_s(3'000'000'000) - c.static_offset_s());
    f.push_back(c.frequency());
    b0.push_back(c.static_offset_s());
  }
  const double sx2 = std::pow(UeClock::stationary_sigma_s(cfg), 2);
  // σ_x = 50e-9·1·sqrt(5/6) s = 45.6 ns.
  EXPECT_NEAR(UeClock::stationary_sigma_s(cfg), 45.64e-9, 0.01e-9);
  const Var vx = variance(x), vf = variance(f), vb = variance(b0);
  EXPECT_NEAR(vx.v / sx2, 1.0, vx.band);
  EXPECT_NEAR(vf.v / std::pow(50e-9, 2), 1.0, vf.band);
  EXPECT_NEAR(vb.v / std::pow(100e-9, 2), 1.0, vb.band);
}

TEST(UeClock, AutocovarianceAfterEpochStepsMatchesTheTransition) {
  // E[x(0)x(T)] = e^{-aT}P11 + g(T)P12 for the stationary process; 25 steps
  // of 40 ms to T = 1 s must give the one-step transition's covariance.
  const UeClockConfig cfg = clock_cfg();
  const double a = 1.0, c = 0.2, T = 1.0, sf = 50e-9;
  const double p11 = sf * sf / (a * (a + c)), p12 = sf * sf / (a + c);
  const double g = (std::exp(-c * T) - std::exp(-a * T)) / (a - c);
  const double expected = std::exp(-a * T) * p11 + g * p12;
  const int n = 4000;
  double sum = 0.0, s0 = 0.0, s1 = 0.0;
  std::vector<double> prod;
  for (int s = 0; s < n; ++s) {
    UeClock clk(cfg, 90'000 + static_cast<uint64_t>(s));
    clk.advance(0);
    const double x0 = clk.offset_s(0) - clk.static_offset_s();
    for (int k = 1; k <= 25; ++k) clk.advance(k * 40'000'000LL);
    const double x1 = clk.offset_s(1'000'000'000) - clk.static_offset_s();
    prod.push_back(x0 * x1);
    sum += x0 * x1;
    s0 += x0 * x0;
    s1 += x1 * x1;
  }
  const double cov = sum / n;
  // The sampling σ of a product mean: sqrt(var(x0·x1)/n).
  double v = 0.0;
  for (double p : prod) v += (p - cov) * (p - cov);
  const double se = std::sqrt(v / (n - 1) / n);
  EXPECT_NEAR(cov, expected, 4.0 * se) << "expected " << expected << " (ratio to P11 " << expected / p11 << ")";
  EXPECT_NEAR(s1 / n / p11, 1.0, 4.0 * std::sqrt(2.0 / n));  // still stationary
}

TEST(UeClock, DisabledIsExactlyZeroAndNeverGoesBack) {
  UeClock off(UeClockConfig{}, 3);
  off.advance(0);
  off.advance(5'000'000'000);
  EXPECT_EQ(off.offset_s(5'000'500'000), 0.0);
  UeClock on(clock_cfg(), 3);
  on.advance(1'000'000'000);
  const double b = on.offset_s(1'000'000'000);
  on.advance(500'000'000);  // earlier: no change
  EXPECT_EQ(on.offset_s(1'000'000'000), b);
}

TEST(TimingErrors, TegsAndTheUeClockShiftTheDelayExactly) {
  const radio::RadioConfig radio = fr1();
  const auto cells = radio::test::paper_cells();
  gnb_emulator::ChannelConfig plain = measurement_channel(), timed = plain;
  timed.timing.ue_clock = clock_cfg();
  timed.timing.gnb_tx_teg_sigma_ns = 2.0;
  timed.timing.ue_rx_teg_sigma_ns = 3.0;
  gnb_emulator::GnbEmulator a(radio, cells, plain), b(radio, cells, timed);
  for (int k = 0; k < 50; ++k) {
    const int64_t t = k * a.epoch_period_ns();
    const Eigen::Vector3d p(0.5 * k, -0.2 * k, 1.0);
    const auto oa = a.epoch(k, t, p), ob = b.epoch(k, t, p);
    ASSERT_EQ(oa.size(), ob.size());
    for (std::size_t i = 0; i < oa.size(); ++i) {
      EXPECT_EQ(ob[i].truth.teg_s, b.tx_teg_s(i) + b.rx_teg_s());
      EXPECT_EQ(ob[i].truth.ue_clock_s, b.ue_clock().offset_s(ob[i].stamp_ns));
      EXPECT_NEAR(ob[i].truth.toa_s - oa[i].truth.toa_s, ob[i].truth.teg_s + ob[i].truth.ue_clock_s, 1e-18);
      EXPECT_EQ(oa[i].truth.teg_s, 0.0);
      EXPECT_EQ(oa[i].truth.ue_clock_s, 0.0);
    }
  }
}

TEST(TimingErrors, TxTegsSpreadAsConfiguredAndTheRxTegIsCommon) {
  const radio::RadioConfig radio = fr1();
  const auto cells = radio::test::paper_cells();
  std::vector<double> tx, rx;
  for (uint64_t s = 1; s <= 600; ++s) {
    gnb_emulator::ChannelConfig ch = measurement_channel();
    ch.seed = s;
    ch.timing.gnb_tx_teg_sigma_ns = 2.0;
    ch.timing.ue_rx_teg_sigma_ns = 3.0;
    gnb_emulator::GnbEmulator e(radio, cells, ch);
    for (std::size_t i = 0; i < cells.size(); ++i) tx.push_back(e.tx_teg_s(i));
    rx.push_back(e.rx_teg_s());
  }
  const Var vt = variance(tx), vr = variance(rx);
  EXPECT_NEAR(vt.v / 4e-18, 1.0, vt.band);
  EXPECT_NEAR(vr.v / 9e-18, 1.0, vr.band);
}

TEST(SlotGeometry, EachGnbSeesTheAntennaAtItsOwnSlot) {
  // 10 m/s along x (a fast case: 2.5 mm per 250 µs slot at 60 kHz SCS).
  const int64_t period = 40'000'000, slot = 250'000;
  gnb_emulator::EpochScheduler s(period, Eigen::Vector3d(0, 0, 1), {0, slot, 2 * slot, 3 * slot, 4 * slot});
  std::vector<gnb_emulator::EpochPose> all;
  for (int64_t t = 0; t <= 200'000'000; t += 5'000'000) {
    gnb_emulator::BasePose p;
    p.stamp_ns = t;
    p.p_BinW = Eigen::Vector3d(10.0 * 1e-9 * static_cast<double>(t), 0, 0);
    for (auto& e : s.feed(p)) all.push_back(e);
    // An epoch is out only once the truth has passed its last slot.
    for (const auto& e : all) EXPECT_LE(e.stamp_ns + 4 * slot, t);
  }
  ASSERT_EQ(all.size(), 5u);  // 0, 40, ..., 160 ms; 200 ms waits for 201 ms
  for (const auto& e : all) {
    ASSERT_EQ(e.p_AinW_slot.size(), 5u);
    EXPECT_NEAR(e.p_AinW.x(), 10e-9 * static_cast<double>(e.stamp_ns), 1e-12);
    for (int i = 0; i < 5; ++i)
      EXPECT_NEAR(e.p_AinW_slot[static_cast<std::size_t>(i)].x(), 10e-9 * static_cast<double>(e.stamp_ns + i * slot),
                  1e-12);
  }
}

TEST(SlotGeometry, TheNodeRangesEachGnbFromItsSlotPosition) {
  const radio::RadioConfig radio = fr1();
  const auto cells = radio::test::paper_cells();
  gnb_emulator::ChannelConfig ch = measurement_channel();
  ch.timing.slot_geometry = gnb_emulator::SlotGeometry::Slot;
  std::vector<gnb_emulator::NetworkEpoch> out;
  gnb_emulator::GnbNode::Sink sink;
  sink.epoch = [&](const gnb_emulator::NetworkEpoch& e) { out.push_back(e); };
  gnb_emulator::GnbNode node(radio, cells, ch, Eigen::Vector3d(0, 0, 1), sink);
  for (int64_t t = 0; t <= 100'000'000; t += 5'000'000) {
    gnb_emulator::BasePose p;
    p.stamp_ns = t;
    p.p_BinW = Eigen::Vector3d(20.0 * 1e-9 * static_cast<double>(t), 0, 0);
    node.ground_truth(p);
  }
  ASSERT_FALSE(out.empty());
  for (const auto& e : out)
    for (const auto& o : e.observations) {
      const auto& c = cells[o.gnb_id - 1];
      const Eigen::Vector3d p_slot(20.0 * 1e-9 * static_cast<double>(o.stamp_ns), 0, 1);
      EXPECT_NEAR(o.truth.range_m, (p_slot - c.p_GinW).norm(), 1e-9);
      if (c.slot_offset > 0) {
        EXPECT_GT(std::abs(o.truth.range_m - (e.pose.p_AinW - c.p_GinW).norm()), 1e-4);
      }
    }
}

TEST(SurveyError, AnnouncedPositionsSpreadAsConfiguredAndTheTruthStays) {
  const radio::RadioConfig radio = fr1();
  const auto cells = radio::test::paper_cells();
  std::vector<double> dx, dz;
  for (uint64_t s = 1; s <= 400; ++s) {
    gnb_emulator::ChannelConfig ch = measurement_channel();
    ch.seed = s;
    ch.timing.survey_horizontal_sigma_m = 2.0;
    ch.timing.survey_vertical_sigma_m = 1.0;
    gnb_emulator::GnbNode node(radio, cells, ch, Eigen::Vector3d(0, 0, 1), {});
    ASSERT_EQ(node.cells().size(), cells.size());
    for (std::size_t i = 0; i < cells.size(); ++i) {
      EXPECT_EQ(node.true_cells()[i].p_GinW, cells[i].p_GinW);
      EXPECT_EQ(node.cells()[i].gnb_id, cells[i].gnb_id);
      dx.push_back(node.cells()[i].p_GinW.x() - cells[i].p_GinW.x());
      dx.push_back(node.cells()[i].p_GinW.y() - cells[i].p_GinW.y());
      dz.push_back(node.cells()[i].p_GinW.z() - cells[i].p_GinW.z());
    }
  }
  const Var vh = variance(dx), vz = variance(dz);
  EXPECT_NEAR(vh.v / 4.0, 1.0, vh.band);
  EXPECT_NEAR(vz.v / 1.0, 1.0, vz.band);
  // Without a survey error the network announces the truth.
  gnb_emulator::GnbNode exact(radio, cells, measurement_channel(), Eigen::Vector3d(0, 0, 1), {});
  for (std::size_t i = 0; i < cells.size(); ++i) EXPECT_EQ(exact.cells()[i].p_GinW, cells[i].p_GinW);
}

TEST(TimingErrors, BadKeysAreRefusedWithTheirName) {
  auto error_of = [](const std::string& overlay) {
    try {
      gnb_emulator::parse_channel(radio::test::scenario_with("paper_fr1.yaml", overlay));
    } catch (const config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of("channel: {ue_clock: {frequency_sigma_ppb: -1}}").find("frequency_sigma_ppb"), std::string::npos);
  EXPECT_NE(error_of("channel: {ue_clock: {drift_ppb: 3}}").find("drift_ppb"), std::string::npos);
  EXPECT_NE(error_of("channel: {teg: {gnb_tx_sigma_ns: 1e9}}").find("gnb_tx_sigma_ns"), std::string::npos);
  EXPECT_NE(error_of("channel: {slot_geometry: slots}").find("slot_geometry"), std::string::npos);
  EXPECT_NE(error_of("channel: {survey_error: {sigma_m: 1}}").find("sigma_m"), std::string::npos);
  const auto t = gnb_emulator::parse_channel(
                     radio::test::scenario_with("paper_fr1.yaml",
                                                "channel: {ue_clock: {offset_sigma_ns: 50, frequency_sigma_ppb: 20}, "
                                                "teg: {gnb_tx_sigma_ns: 1.5}, slot_geometry: slot, "
                                                "survey_error: {horizontal_sigma_m: 0.5}}"))
                     .timing;
  EXPECT_EQ(t.ue_clock.offset_sigma_ns, 50.0);
  EXPECT_EQ(t.ue_clock.frequency_sigma_ppb, 20.0);
  EXPECT_EQ(t.gnb_tx_teg_sigma_ns, 1.5);
  EXPECT_EQ(t.slot_geometry, gnb_emulator::SlotGeometry::Slot);
  EXPECT_EQ(t.survey_horizontal_sigma_m, 0.5);
}
