// The nodes: each core's policies behind typed inputs and a sink, as the
// DDS shells and the batch runner both drive them (docs/architecture.md,
// "Nodes"). Synthetic data from tests/support; the smoke scenario where a
// node needs a whole radio configuration.
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "nr5g/factor_graph/factor_graph_node.hpp"
#include "nr5g/gnb_emulator/gnb_node.hpp"
#include "nr5g/pipeline/run_config.hpp"
#include "nr5g/pose_fusion/pose_fusion_node.hpp"
#include "nr5g/rem_mapper/rem_node.hpp"
#include "nr5g/ue_receiver/receiver_node.hpp"
#include "synthetic.hpp"

namespace {

using namespace nr5g;

/// The synthetic ranges as ue_receiver's measurement epoch.
radio::MeasurementEpoch as_measurements(const nav::RangeEpoch& e) {
  radio::MeasurementEpoch m;
  m.stamp_ns = e.stamp_ns;
  for (const auto& r : e.ranges) {
    radio::GnbMeasurement g;
    g.gnb_id = r.gnb_id;
    g.range_m = r.range_m;
    g.range_sigma_m = r.sigma_m;
    g.flags = radio::kMeasValid | radio::kMeasRangeValid;
    m.gnbs.push_back(g);
  }
  return m;
}

}  // namespace

TEST(ReceiverNode, CellsAreCompleteOnlyOnceEveryAnnouncedCellIsKnown) {
  const auto run = pipeline::load_run_config("smoke", "default");
  ue_receiver::ReceiverNode rx(run.radio, run.rx, run.epoch_ns(), run.tdoa(), {});
  const auto n = static_cast<uint32_t>(run.cells.size());
  ASSERT_GE(n, 3u);
  EXPECT_FALSE(rx.cells().complete());
  for (uint32_t i = 0; i + 1 < n; ++i) rx.cell(run.cells[i], n);
  EXPECT_FALSE(rx.cells().complete());
  rx.cell(run.cells[0], n);  // a repeated announcement adds nothing
  EXPECT_EQ(rx.cells().known(), n - 1);
  rx.cell(run.cells[n - 1], n);
  EXPECT_TRUE(rx.cells().complete());
}

TEST(ReceiverNode, AnEpochGoesOutWhenEveryCellIsHeardOrWhenTheSourceClosesIt) {
  const auto run = pipeline::load_run_config("smoke", "default");
  std::vector<ue_receiver::ReceiverEpoch> out;
  std::vector<std::string> fix_rejects;
  ue_receiver::ReceiverNode::Sink rx_sink;
  rx_sink.epoch = [&](const ue_receiver::ReceiverEpoch& e) { out.push_back(e); };
  rx_sink.reject = [&](ue_receiver::RejectKind k, ue_receiver::RejectReason, const std::string& what) {
    if (k == ue_receiver::RejectKind::Fix) fix_rejects.push_back(what);
  };
  ue_receiver::ReceiverNode rx(run.radio, run.rx, run.epoch_ns(), run.tdoa(), rx_sink);
  std::vector<gnb_emulator::NetworkEpoch> epochs;
  gnb_emulator::GnbNode gnb(run.radio, run.cells, run.channel, run.scenario.p_AinB,
                            {[&](const gnb_emulator::NetworkEpoch& e) { epochs.push_back(e); }});
  for (const auto& c : gnb.cells()) rx.cell(c, static_cast<uint32_t>(gnb.cells().size()));
  // The robot standing at the origin for two epochs.
  gnb.ground_truth({0, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()});
  gnb.ground_truth({gnb.epoch_period_ns(), Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()});
  ASSERT_EQ(epochs.size(), 2u);
  ASSERT_EQ(epochs[0].observations.size(), run.cells.size());

  // Epoch 0, every cell heard: out with the last observation, with a fix.
  for (const auto& o : epochs[0].observations) {
    EXPECT_TRUE(out.empty());
    rx.prs(o);
  }
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].epoch_index, 0);
  EXPECT_TRUE(out[0].has_fix());
  EXPECT_EQ(out[0].measurements.gnbs.size(), run.cells.size());
  for (const auto& g : out[0].measurements.gnbs)
    EXPECT_EQ(g.flags & (radio::kMeasValid | radio::kMeasRangeValid), radio::kMeasValid | radio::kMeasRangeValid);
  EXPECT_LT((out[0].result.fix.p_UinW - epochs[0].pose.p_AinW).head<2>().norm(), 0.05);

  // Epoch 1 with two gNBs only: held until closed, then out without a fix.
  rx.prs(epochs[1].observations[0]);
  rx.prs(epochs[1].observations[1]);
  EXPECT_EQ(out.size(), 1u);
  rx.close_through(1);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].epoch_index, 1);
  EXPECT_EQ(out[1].stamp_ns, run.epoch_ns());
  EXPECT_FALSE(out[1].has_fix());
  EXPECT_EQ(out[1].measurements.gnbs.size(), 2u);
  ASSERT_EQ(fix_rejects.size(), 1u);
  EXPECT_NE(fix_rejects[0].find("fix of epoch 1"), std::string::npos) << fix_rejects[0];
}

TEST(PoseFusionNode, ReportsEachHealthChangeOnceAndCoastsThroughAnOutage) {
  nav::EkfConfig cfg;
  cfg.p_AinB = Eigen::Vector3d(0.0, 0.0, 1.0);
  std::vector<std::pair<nav::EkfHealth, nav::EkfHealth>> changes;
  std::vector<time::Ns> coasting_at;
  uint64_t poses = 0;
  pose_fusion::PoseFusionNode::Sink sink;
  sink.pose = [&](const nav::PoseWithCov& p) {
    EXPECT_TRUE(p.valid);
    ++poses;
  };
  sink.health = [&](nav::EkfHealth from, nav::EkfHealth to, const std::string&, time::Ns t) {
    EXPECT_NE(from, to);
    if (!changes.empty()) {
      EXPECT_EQ(changes.back().second, from);  // a chain, nothing repeated
    }
    changes.push_back({from, to});
    if (to == nav::EkfHealth::Coasting) coasting_at.push_back(t);
  };
  pose_fusion::PoseFusionNode node(cfg, sink);
  test::SynthOptions o;
  o.duration_s = 25.0;
  o.outage_start_s = 12.0;
  o.outage_length_s = 5.0;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01(0.0, 1.0);
  test::SynthSink s;
  uint64_t imu = 0;
  s.imu = [&](const nav::ImuSample& x) {
    ++imu;
    node.imu(x);
  };
  s.odom = [&](const nav::OdomSample& x) { node.odom(x); };
  s.ranges = [&](const nav::RangeEpoch& e, const Eigen::Vector3d& pA) {
    node.fix(test::noisy_fix(e.stamp_ns, pA, rng, n01));
  };
  test::run_synthetic(o, s);
  // Coasting once, coast_after_s (2 s) into the outage, and back to ok after it.
  ASSERT_EQ(coasting_at.size(), 1u);
  EXPECT_NEAR(time::to_sec(coasting_at[0]), 12.0 + cfg.coast_after_s, 0.1);
  ASSERT_FALSE(changes.empty());
  EXPECT_EQ(changes.back().second, nav::EkfHealth::Ok);
  EXPECT_EQ(node.published(), poses);
  EXPECT_EQ(node.withheld(), 0u);
  EXPECT_GT(poses, imu - 1000);  // everything but the start-up
}

TEST(FactorGraphNode, TightTakesTheRangesOfKnownCellsAndReportsCoastingOnce) {
  factor_graph::SmootherConfig cfg;
  cfg.p_AinB = Eigen::Vector3d(0.0, 0.0, 1.0);
  const time::Ns epoch_ns = time::from_sec(1.0 / 25.0);
  std::vector<std::pair<bool, time::Ns>> coasting;
  uint64_t localizations = 0, imu = 0, refused = 0, first = 0;
  factor_graph::FactorGraphNode::Sink sink;
  sink.localization = [&](const nav::PoseWithCov& l) {
    EXPECT_TRUE(l.valid);
    if (localizations++ == 0) first = imu;
  };
  sink.coasting = [&](bool c, time::Ns t) { coasting.push_back({c, t}); };
  factor_graph::FactorGraphNode node(cfg, epoch_ns, false, sink);
  ASSERT_FALSE(node.loose());
  const auto gnbs = test::paper_gnbs();
  test::SynthOptions o;
  o.duration_s = 20.0;
  o.outage_start_s = 10.0;
  o.outage_length_s = 4.0;
  test::SynthSink s;
  s.imu = [&](const nav::ImuSample& x) {
    ++imu;
    node.imu(x);
  };
  s.odom = [&](const nav::OdomSample& x) { node.odom(x); };
  s.ranges = [&](const nav::RangeEpoch& e, const Eigen::Vector3d&) {
    if (time::to_sec(e.stamp_ns) >= 1.0 && node.published() == 0 && refused == 0) {
      // Before any cell is announced, nothing is usable: a reject.
      EXPECT_FALSE(node.measurements(as_measurements(e)));
      ++refused;
      for (std::size_t g = 0; g < gnbs.size(); ++g) node.cell(static_cast<uint32_t>(g), gnbs[g]);
    }
    if (refused > 0) {
      EXPECT_TRUE(node.measurements(as_measurements(e)));
    }
  };
  test::run_synthetic(o, s);
  EXPECT_EQ(refused, 1u);
  ASSERT_EQ(coasting.size(), 2u);  // into the outage and out of it, once each
  EXPECT_TRUE(coasting[0].first);
  EXPECT_FALSE(coasting[1].first);
  EXPECT_GT(time::to_sec(coasting[0].second), 10.0);
  EXPECT_LT(time::to_sec(coasting[0].second), 12.0);
  EXPECT_GE(time::to_sec(coasting[1].second), 14.0);
  EXPECT_LT(time::to_sec(coasting[1].second), 14.5);
  EXPECT_EQ(node.published(), localizations);
  EXPECT_EQ(localizations, imu - first + 1);  // one per IMU sample from the first on
  EXPECT_LT(first, 10u * 200u);
}

TEST(FactorGraphNode, LooseTakesOneEkfPosePerEpochAndIgnoresRanges) {
  factor_graph::SmootherConfig cfg;
  cfg.coupling = factor_graph::Coupling::Loose;
  cfg.p_AinB = Eigen::Vector3d(0.0, 0.0, 1.0);
  const time::Ns epoch_ns = time::from_sec(1.0 / 25.0);
  factor_graph::FactorGraphNode node(cfg, epoch_ns, false, {});
  ASSERT_TRUE(node.loose());
  test::SynthOptions o;
  o.duration_s = 10.0;
  uint64_t poses_offered = 0;
  test::SynthSink s;
  s.truth = [&](const sim::TruthSample& t) {
    // An EKF pose of the base at every 200 Hz truth sample.
    nav::PositionFix f;
    f.stamp_ns = t.stamp_ns;
    f.p_inW = t.p_BinW;
    f.cov = Eigen::Matrix3d::Identity() * 1e-4;
    f.point = nav::FixPoint::Base;
    node.ue_pose(f);
    ++poses_offered;
  };
  s.imu = [&](const nav::ImuSample& x) { node.imu(x); };
  s.ranges = [&](const nav::RangeEpoch& e, const Eigen::Vector3d&) {
    EXPECT_TRUE(node.measurements(as_measurements(e)));  // not this coupling's input: ignored
  };
  test::run_synthetic(o, s);
  const auto& c = node.smoother().counters();
  uint64_t fixes = c.accepted_of(nav::Stream::Fix);
  for (std::size_t r = 0; r < static_cast<std::size_t>(nav::Reason::kCount); ++r)
    fixes += c.get(nav::Stream::Fix, static_cast<nav::Reason>(r));
  EXPECT_EQ(c.accepted_of(nav::Stream::Range), 0u);
  ASSERT_GT(poses_offered, 1900u);
  // One per 25 Hz epoch of the 10 s (not one per 200 Hz pose).
  EXPECT_GE(fixes, 240u);
  EXPECT_LE(fixes, 251u);
}

TEST(RemNode, AnEpochWithARefusedSampleIsReportedAndAValidOneMapped) {
  const auto run = pipeline::load_run_config("smoke", "default");
  uint64_t poses = 0;
  rem_mapper::RemNode node(run.rem, run.radio, run.cells, run.ekf, run.scenario.p_AinB, run.scenario.seed, 0,
                           {[&](const rem_mapper::RssiFix&) { ++poses; }});
  EXPECT_FALSE(node.tracks());
  for (int k = 0; k <= 10; ++k)
    node.localization(k * 10'000'000, Eigen::Vector3d(1.0, 2.0, 0.0), Eigen::Quaterniond::Identity());
  radio::MeasurementEpoch e;
  e.stamp_ns = 50'000'000;
  for (const auto& c : run.cells) {
    radio::GnbMeasurement g;
    g.gnb_id = c.gnb_id;
    g.rssi_dbm = -80.0;
    g.flags = radio::kMeasRssiValid;
    e.gnbs.push_back(g);
  }
  EXPECT_TRUE(node.measurements(e));
  EXPECT_GT(node.mapper().map().measured_cells(), 0u);
  e.stamp_ns = 60'000'000;
  e.gnbs[0].rssi_dbm = 500.0;  // no receiver measures +500 dBm
  EXPECT_FALSE(node.measurements(e));
  e.gnbs[0].flags = 0;  // not flagged valid: not looked at
  e.stamp_ns = 70'000'000;
  EXPECT_TRUE(node.measurements(e));
  EXPECT_EQ(node.poses(), poses);
}
