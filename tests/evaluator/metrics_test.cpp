#include <cmath>

#include <gtest/gtest.h>

#include "nr5g/evaluator/metrics.hpp"

using nr5g::eval::TumPose;

namespace {
std::vector<TumPose> line(int n, double vx) {
  std::vector<TumPose> t;
  for (int i = 0; i < n; ++i)
    t.push_back({nr5g::time::Ns{i} * 5'000'000, {vx * i * 0.005, 0.0, 0.0}, Eigen::Quaterniond::Identity()});
  return t;
}
}  // namespace

TEST(Metrics, SummaryOfStraightLine) {
  const auto s = nr5g::eval::summarize(line(201, 1.0));
  EXPECT_EQ(s.count, 201u);
  EXPECT_NEAR(s.duration_s, 1.0, 1e-12);
  EXPECT_NEAR(s.rate_hz, 200.0, 1e-9);
  EXPECT_NEAR(s.path_length_m, 1.0, 1e-9);
}

TEST(Metrics, InterpolatesGroundTruthBetweenSamples) {
  const auto gt = line(3, 1.0);
  Eigen::Vector3d p;
  ASSERT_TRUE(nr5g::eval::interpolate(gt, 2'500'000, p));
  EXPECT_NEAR(p.x(), 0.0025, 1e-12);
  EXPECT_FALSE(nr5g::eval::interpolate(gt, 20'000'000, p));
}

TEST(Metrics, Rmse2dIgnoresZAndMatchesHandComputation) {
  const auto gt = line(101, 1.0);
  std::vector<TumPose> est;
  // errors alternate (3,4) -> 5 m and (0,0) -> 0 m, with a large z error that must not count.
  for (int i = 0; i <= 100; i += 10) {
    TumPose p = gt[static_cast<std::size_t>(i)];
    if ((i / 10) % 2 == 0) p.p += Eigen::Vector3d(3, 4, 100);
    est.push_back(p);
  }
  const auto e = nr5g::eval::error_2d(gt, est);
  EXPECT_EQ(e.count, 11u);
  // six of eleven at 5 m
  EXPECT_NEAR(e.rmse_m, std::sqrt(6.0 * 25.0 / 11.0), 1e-9);
  EXPECT_NEAR(e.max_m, 5.0, 1e-12);
}

TEST(Metrics, SegmentLimitsSelectStamps) {
  const auto gt = line(101, 1.0);
  auto est = gt;
  for (auto& p : est) p.p.y() += p.stamp_ns < 250'000'000 ? 1.0 : 0.0;
  EXPECT_NEAR(nr5g::eval::error_2d(gt, est, 0, 245'000'000).rmse_m, 1.0, 1e-12);
  EXPECT_NEAR(nr5g::eval::error_2d(gt, est, 250'000'000).rmse_m, 0.0, 1e-12);
}
