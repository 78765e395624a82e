// UeReceiver: each bad input rejected with its reason (and counted), and the
// emulator -> receiver pipeline on paper_fr1.
#include <gtest/gtest.h>

#include "nr5g/gnb_emulator/gnb_emulator.hpp"
#include "nr5g/ue_receiver/ue_receiver.hpp"
#include "radio_test_util.hpp"

using namespace nr5g;
using namespace nr5g::ue_receiver;

namespace {

struct Fixture {
  radio::RadioConfig radio;
  std::vector<radio::CellConfig> cells;
  gnb_emulator::ChannelConfig channel;
  UeReceiverConfig rx;
  explicit Fixture(const std::string& file) {
    const config::Node root = radio::test::scenario(file);
    radio = radio::parse_radio(root);
    cells = radio::parse_cells(root, radio);
    channel = gnb_emulator::parse_channel(root);
    rx = parse_ue_receiver(root);
  }
};

constexpr int64_t kEpochNs = 1'000'000'000;

class UeReceiverRejects : public ::testing::Test {
 protected:
  Fixture fx{"paper_fr1.yaml"};
  gnb_emulator::GnbEmulator emu{fx.radio, fx.cells, fx.channel};
  UeReceiver rx{fx.radio, fx.cells, fx.rx};
  std::vector<radio::PrsObservation> obs = emu.epoch(25, kEpochNs, {0, 0, 1});
  int64_t now = kEpochNs + 2'000'000;

  uint64_t count(RejectReason r) const { return rx.rejects()[static_cast<std::size_t>(r)]; }
};

}  // namespace

TEST_F(UeReceiverRejects, AcceptsAGoodObservation) {
  const RangeResult r = rx.measure(obs[0], now);
  EXPECT_EQ(r.reason, RejectReason::None);
  EXPECT_NEAR(r.range_m, obs[0].truth.range_m, 0.05);
}

TEST_F(UeReceiverRejects, RejectsNaNResourceElement) {
  obs[0].res[17] = {std::numeric_limits<float>::quiet_NaN(), 0.0f};
  EXPECT_EQ(rx.measure(obs[0], now).reason, RejectReason::NonFinite);
  EXPECT_EQ(count(RejectReason::NonFinite), 1u);
}

TEST_F(UeReceiverRejects, RejectsInfiniteRssi) {
  obs[1].rssi_dbm = std::numeric_limits<double>::infinity();
  EXPECT_EQ(rx.measure(obs[1], now).reason, RejectReason::NonFinite);
}

TEST_F(UeReceiverRejects, RejectsNaNMeasurementLevelToa) {
  obs[1].kind = radio::ObservationKind::Measurement;
  obs[1].toa_s = std::numeric_limits<double>::quiet_NaN();
  obs[1].toa_sigma_s = 1e-9;
  EXPECT_EQ(rx.measure(obs[1], now).reason, RejectReason::NonFinite);
}

TEST_F(UeReceiverRejects, RejectsStaleSample) {
  EXPECT_EQ(rx.measure(obs[0], now + 300'000'000).reason, RejectReason::Stale);
  EXPECT_EQ(count(RejectReason::Stale), 1u);
}

TEST_F(UeReceiverRejects, RejectsFutureSample) {
  EXPECT_EQ(rx.measure(obs[0], kEpochNs - 100'000'000).reason, RejectReason::Future);
}

TEST_F(UeReceiverRejects, RejectsDuplicateSample) {
  EXPECT_EQ(rx.measure(obs[2], now).reason, RejectReason::None);
  EXPECT_EQ(rx.measure(obs[2], now).reason, RejectReason::Duplicate);
  EXPECT_EQ(count(RejectReason::Duplicate), 1u);
}

TEST_F(UeReceiverRejects, RejectsUnknownGnb) {
  obs[0].gnb_id = 99;
  EXPECT_EQ(rx.measure(obs[0], now).reason, RejectReason::UnknownGnb);
}

TEST_F(UeReceiverRejects, RejectsWrongResourceElementCount) {
  obs[0].res.resize(100);
  EXPECT_EQ(rx.measure(obs[0], now).reason, RejectReason::BadLayout);
}

TEST_F(UeReceiverRejects, RejectsNoiseOnlyAsLowSnr) {
  std::mt19937_64 rng(1);
  std::normal_distribution<float> n01(0.0f, 0.7f);
  for (auto& y : obs[3].res) y = {n01(rng), n01(rng)};
  EXPECT_EQ(rx.measure(obs[3], now).reason, RejectReason::LowSnr);
}

TEST_F(UeReceiverRejects, FewerThanThreeGnbsGiveNoFix) {
  obs.resize(2);
  const FixResult f = rx.process_epoch(obs, now, kEpochNs);
  EXPECT_EQ(f.reason, RejectReason::TooFewGnbs);
  EXPECT_EQ(count(RejectReason::TooFewGnbs), 1u);
}

TEST_F(UeReceiverRejects, BadSamplesDoNotPreventAFixFromTheRest) {
  obs[0].res[0] = {std::numeric_limits<float>::infinity(), 0.0f};
  obs[4].gnb_id = 42;
  const FixResult f = rx.process_epoch(obs, now, kEpochNs);
  EXPECT_EQ(f.reason, RejectReason::None);
  EXPECT_EQ(f.fix.n_used, 3u);
  EXPECT_LT((f.fix.p_UinW - Eigen::Vector3d(0, 0, 1)).head<2>().norm(), 0.05);
}

// multilateration.nlos_weighting: a range the detector scores NLoS enters the
// fix with the mixture's mean and variance (nav/nlos_weighting.hpp), so one
// late first path no longer drags the fix, and the fix's covariance says
// which direction the remaining ranges leave open.
TEST(UeReceiverNlosWeighting, AScoredLateRangeNoLongerDragsTheFix) {
  Fixture fx{"paper_fr1.yaml"};
  const Eigen::Vector3d truth(20.0, -10.0, 1.0);
  auto epoch = [&](double late_score) {
    std::vector<RangeResult> ranges;
    for (const radio::CellConfig& c : fx.cells) {
      RangeResult r;
      r.gnb_id = c.gnb_id;
      r.stamp_ns = kEpochNs;
      r.range_m = (truth - c.p_GinW).norm();
      r.sigma_m = 0.3;
      r.nlos_score = 0.02;
      ranges.push_back(r);
    }
    ranges[1].range_m += 18.0;  // a late first path
    ranges[1].nlos_score = late_score;
    return ranges;
  };
  UeReceiverConfig plain = fx.rx, weighted = fx.rx;
  weighted.nlos_weighting.enabled = true;
  UeReceiver a{fx.radio, fx.cells, plain}, b{fx.radio, fx.cells, weighted};
  const FixResult fa = a.solve(kEpochNs, epoch(0.95)), fb = b.solve(kEpochNs, epoch(0.95));
  ASSERT_EQ(fa.reason, RejectReason::None);
  ASSERT_EQ(fb.reason, RejectReason::None);
  const double ea = (fa.fix.p_UinW - truth).head<2>().norm(), eb = (fb.fix.p_UinW - truth).head<2>().norm();
  EXPECT_GT(ea, 2.0);  // unweighted: the late range pulls the fix metres off
  EXPECT_LT(eb, 0.5);
  EXPECT_GT((fb.fix.cov_p_m2.topLeftCorner<2, 2>().trace()), (fa.fix.cov_p_m2.topLeftCorner<2, 2>().trace()));
  // A missed detection (scored LoS among ranges scored a little NLoS) drags
  // the weighted fix further than the plain one: the weighting is only as
  // good as the detector, and a small score already costs metres of σ.
  UeReceiver c{fx.radio, fx.cells, weighted};
  const FixResult fc = c.solve(kEpochNs, epoch(0.0));
  EXPECT_GT((fc.fix.p_UinW - truth).head<2>().norm(), ea);
}

// The pipeline on a short straight line: both profiles against their expectations.
TEST(UeReceiverPipeline, PaperFr1StraightLineBothProfiles) {
  Fixture fx("paper_fr1.yaml");
  for (const bool paper : {false, true}) {
    gnb_emulator::GnbEmulator emu(fx.radio, fx.cells, fx.channel);
    UeReceiverConfig cfg = fx.rx;
    if (paper) {
      cfg.toa.method = ToaMethod::WholeSamplePeak;
      cfg.solver = Solver::Genetic;
    }
    UeReceiver rx(fx.radio, fx.cells, cfg);
    double se = 0.0, heb2 = 0.0;
    int n = 0;
    for (int k = 0; k < 100; ++k) {
      const int64_t t = kEpochNs + k * emu.epoch_period_ns();
      const Eigen::Vector3d p(0.04 * k, 0.02 * k, 1.0);  // 1.1 m/s
      const FixResult f = rx.process_epoch(emu.epoch(k, t, p), t + 2'000'000, t);
      ASSERT_EQ(f.reason, RejectReason::None);
      se += (f.fix.p_UinW - p).head<2>().squaredNorm();
      heb2 += f.bound.heb_m * f.bound.heb_m;
      ++n;
    }
    const double rmse = std::sqrt(se / n);
    std::printf("paper_fr1 %s: 2D RMSE %.4f m (HEB %.5f m)\n", paper ? "paper" : "default", rmse, std::sqrt(heb2 / n));
    if (paper) {
      EXPECT_GT(rmse, 0.2);  // whole-sample: ≈ 0.6 m expected
      EXPECT_LT(rmse, 1.2);
    } else {
      EXPECT_LT(rmse, 0.10);  // issue 3 target
    }
  }
}
