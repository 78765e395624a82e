#include "nr5g/radio/cell_guard.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace nr5g::radio {
namespace {

TEST(CellGuard, AKnownGnbMovesOnlyWithAHigherVersion) {
  CellGuard g;
  const Eigen::Vector3d p(100.0, 50.0, 25.0);
  EXPECT_EQ(g.check(1, p, 1).verdict, CellVerdict::New);
  EXPECT_EQ(g.check(1, p, 1).verdict, CellVerdict::Repeat);  // the latched sample again
  const auto moved = g.check(1, p + Eigen::Vector3d(200.0, 0.0, 0.0), 1);
  EXPECT_EQ(moved.verdict, CellVerdict::Refused);
  EXPECT_NEAR(moved.moved_m, 200.0, 1e-9);
  EXPECT_EQ(moved.known_version, 1u);
  EXPECT_EQ(g.check(1, p + Eigen::Vector3d(0.0, 0.0, 5.0), 0).verdict, CellVerdict::Refused);  // older version
  EXPECT_EQ(g.check(1, p, 1).verdict, CellVerdict::Repeat);  // the refused one did not move it
  EXPECT_EQ(g.check(1, p + Eigen::Vector3d(200.0, 0.0, 0.0), 2).verdict, CellVerdict::Moved);
  EXPECT_EQ(g.check(1, p, 2).verdict, CellVerdict::Refused);  // back, same version: a move again
  EXPECT_EQ(g.check(2, p, 1).verdict, CellVerdict::New);      // another gNB
  EXPECT_EQ(g.known(), 2u);
}

TEST(CellGuard, ANonFinitePositionIsRefusedAndLearnsNothing) {
  CellGuard g;
  EXPECT_EQ(g.check(3, Eigen::Vector3d(NAN, 0.0, 25.0), 1).verdict, CellVerdict::NonFinite);
  EXPECT_EQ(g.known(), 0u);
  EXPECT_STREQ(to_string(CellVerdict::Refused), "cell_moved");
  EXPECT_STREQ(to_string(CellVerdict::NonFinite), "non_finite");
}

TEST(CellGuard, AMoveWithinTheToleranceIsARepeat) {
  CellGuard g(0.01);
  const Eigen::Vector3d p(0.0, 0.0, 25.0);
  g.check(1, p, 1);
  EXPECT_EQ(g.check(1, p + Eigen::Vector3d(0.005, 0.0, 0.0), 1).verdict, CellVerdict::Repeat);
  EXPECT_EQ(g.check(1, p + Eigen::Vector3d(0.02, 0.0, 0.0), 1).verdict, CellVerdict::Refused);
}

}  // namespace
}  // namespace nr5g::radio
