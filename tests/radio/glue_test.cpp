// The glue the services and the batch runner share: epoch scheduling from
// the truth stream, the per-epoch bound, and epoch assembly at the receiver.
#include <gtest/gtest.h>

#include "nr5g/gnb_emulator/epoch_scheduler.hpp"
#include "nr5g/ue_receiver/epoch_assembler.hpp"

using nr5g::gnb_emulator::BasePose;
using nr5g::gnb_emulator::EpochScheduler;
using nr5g::radio::PrsObservation;
using nr5g::ue_receiver::EpochAssembler;

namespace {
BasePose pose_at(int64_t t_ns, double vx) {
  BasePose p;
  p.stamp_ns = t_ns;
  p.p_BinW = Eigen::Vector3d(vx * static_cast<double>(t_ns) * 1e-9, 0.0, 0.0);
  return p;
}
PrsObservation obs(uint32_t gnb, int64_t epoch) {
  PrsObservation o;
  o.gnb_id = gnb;
  o.epoch_index = epoch;
  return o;
}
}  // namespace

TEST(EpochScheduler, YieldsEveryEpochOnceWithInterpolatedAntenna) {
  const int64_t period = 28'571'429;  // 35 Hz: not a multiple of the 5 ms truth period
  EpochScheduler s(period, Eigen::Vector3d(0, 0, 1));
  std::vector<nr5g::gnb_emulator::EpochPose> all;
  for (int64_t t = 0; t <= 1'000'000'000; t += 5'000'000)
    for (const auto& e : s.feed(pose_at(t, 1.0))) all.push_back(e);
  ASSERT_EQ(all.size(), 35u);  // epochs 0..34: 35 x 28.571429 ms is just past 1 s
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(all[i].epoch_index, static_cast<int64_t>(i));
    EXPECT_EQ(all[i].stamp_ns, static_cast<int64_t>(i) * period);
    EXPECT_NEAR(all[i].p_AinW.x(), static_cast<double>(all[i].stamp_ns) * 1e-9, 1e-9);  // 1 m/s
    EXPECT_NEAR(all[i].p_AinW.z(), 1.0, 1e-12);  // lever arm
  }
}

TEST(EpochScheduler, IgnoresSamplesThatDoNotMoveForward) {
  EpochScheduler s(40'000'000, Eigen::Vector3d::Zero());
  EXPECT_EQ(s.feed(pose_at(0, 1.0)).size(), 1u);
  EXPECT_EQ(s.feed(pose_at(0, 1.0)).size(), 0u);
  EXPECT_EQ(s.feed(pose_at(40'000'000, 1.0)).size(), 1u);
  EXPECT_EQ(s.feed(pose_at(20'000'000, 1.0)).size(), 0u);
}

TEST(EpochBound, UsesTheTrueCrlbAndGeometry) {
  std::vector<nr5g::radio::CellConfig> cells(4);
  const double xy[4][2] = {{800, -800}, {-800, -800}, {1000, 0}, {-700, 700}};
  std::vector<PrsObservation> o;
  for (int i = 0; i < 4; ++i) {
    cells[static_cast<std::size_t>(i)].gnb_id = static_cast<uint32_t>(i + 1);
    cells[static_cast<std::size_t>(i)].p_GinW = Eigen::Vector3d(xy[i][0], xy[i][1], 25);
    o.push_back(obs(static_cast<uint32_t>(i + 1), 0));
    o.back().truth.range_crlb_m = 0.1;
  }
  nr5g::gnb_emulator::EpochPose e;
  e.p_AinW = Eigen::Vector3d(0, 0, 1);
  const auto b = nr5g::gnb_emulator::epoch_bound(e, o, cells);
  ASSERT_EQ(b.gnb_ids.size(), 4u);
  EXPECT_TRUE(b.observable);
  // HEB = sigma * HDOP: about 0.1 m for this spread of gNBs; PEB much larger (z poorly observed).
  EXPECT_GT(b.heb_m, 0.05);
  EXPECT_LT(b.heb_m, 0.2);
  EXPECT_GT(b.peb_m, 5 * b.heb_m);
}

TEST(EpochAssembler, CompletesWhenAllGnbsReported) {
  EpochAssembler a(3);
  EXPECT_TRUE(a.add(obs(1, 0)).epochs.empty());
  EXPECT_TRUE(a.add(obs(2, 0)).epochs.empty());
  const auto out = a.add(obs(3, 0));
  ASSERT_EQ(out.epochs.size(), 1u);
  EXPECT_EQ(out.epochs[0].size(), 3u);
}

TEST(EpochAssembler, AnEpochFarEnoughBehindIsHandedOutIncomplete) {
  EpochAssembler a(5, 2);
  a.add(obs(1, 7));
  a.add(obs(2, 7));
  EXPECT_TRUE(a.add(obs(1, 8)).epochs.empty()) << "one epoch newer: 7 may still complete";
  const auto out = a.add(obs(1, 9));
  ASSERT_EQ(out.epochs.size(), 1u);
  EXPECT_EQ(out.epochs[0].size(), 2u);
  EXPECT_EQ(out.epochs[0][0].epoch_index, 7);
  const auto rest = a.flush();
  ASSERT_EQ(rest.epochs.size(), 2u);
  EXPECT_EQ(rest.epochs[0][0].epoch_index, 8);
  EXPECT_EQ(rest.epochs[1][0].epoch_index, 9);
}

// DDS orders samples per gNB (instance), not across gNBs: a later epoch's
// sample may overtake; the epoch still completes.
TEST(EpochAssembler, ToleratesReorderingAcrossGnbs) {
  EpochAssembler a(3, 2);
  a.add(obs(1, 4));
  EXPECT_TRUE(a.add(obs(1, 5)).epochs.empty());
  a.add(obs(2, 4));
  const auto out = a.add(obs(3, 4));
  ASSERT_EQ(out.epochs.size(), 1u);
  EXPECT_EQ(out.epochs[0].size(), 3u);
  a.add(obs(2, 5));
  const auto out5 = a.add(obs(3, 5));
  ASSERT_EQ(out5.epochs.size(), 1u);
  EXPECT_EQ(out5.epochs[0].size(), 3u);
}

TEST(EpochAssembler, CompletingAnEpochHandsOutOlderPartialOnesFirst) {
  EpochAssembler a(2, 5);
  a.add(obs(1, 1));
  a.add(obs(1, 2));
  const auto out = a.add(obs(2, 2));
  ASSERT_EQ(out.epochs.size(), 2u);
  EXPECT_EQ(out.epochs[0][0].epoch_index, 1);
  EXPECT_EQ(out.epochs[1].size(), 2u);
  EXPECT_EQ(a.add(obs(2, 1)).late.size(), 1u);
}

TEST(EpochAssembler, LateObservationsAreSetAside) {
  EpochAssembler a(2);
  a.add(obs(1, 3));
  a.add(obs(2, 3));  // epoch 3 complete
  const auto late = a.add(obs(2, 3));
  EXPECT_TRUE(late.epochs.empty());
  EXPECT_EQ(late.late.size(), 1u);
  EXPECT_EQ(a.add(obs(1, 2)).late.size(), 1u);
}

// The source's progress closes an epoch a gNB in outage never completes,
// without waiting for newer epochs; what comes for it afterwards is late.
TEST(EpochAssembler, TheSourcesProgressClosesPartialEpochs) {
  EpochAssembler a(3, 4);
  a.add(obs(1, 10));
  a.add(obs(2, 10));
  a.add(obs(1, 11));
  EXPECT_FALSE(a.close_through(9).epochs.size()) << "nothing at or before 9";
  const auto out = a.close_through(10);
  ASSERT_EQ(out.epochs.size(), 1u);
  EXPECT_EQ(out.epochs[0].size(), 2u);
  EXPECT_EQ(out.epochs[0][0].epoch_index, 10);
  EXPECT_TRUE(a.pending()) << "epoch 11 still being assembled";
  EXPECT_EQ(a.add(obs(3, 10)).late.size(), 1u);
  // An epoch the source closed with nothing heard at all: its observations are late too.
  a.close_through(13);
  EXPECT_FALSE(a.pending());
  EXPECT_EQ(a.add(obs(1, 12)).late.size(), 1u);
  EXPECT_TRUE(a.add(obs(1, 14)).late.empty());
}
