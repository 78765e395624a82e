// The emulator's side of the glue the services and the batch runner share:
// epoch scheduling from the truth stream and the per-epoch bound. The
// receiver's side (epoch assembly): tests/ue_receiver.
#include <gtest/gtest.h>

#include "nr5g/gnb_emulator/epoch_scheduler.hpp"
#include "radio_test_util.hpp"

using nr5g::gnb_emulator::BasePose;
using nr5g::gnb_emulator::EpochScheduler;
using nr5g::radio::PrsObservation;
using nr5g::radio::test::obs;

namespace {
BasePose pose_at(int64_t t_ns, double vx) {
  BasePose p;
  p.stamp_ns = t_ns;
  p.p_BinW = Eigen::Vector3d(vx * static_cast<double>(t_ns) * 1e-9, 0.0, 0.0);
  return p;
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
    EXPECT_NEAR(all[i].p_AinW.z(), 1.0, 1e-12);                                         // lever arm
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
