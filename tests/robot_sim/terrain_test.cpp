#include "nr5g/robot_sim/terrain.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace nr5g::sim {
namespace {

TEST(Terrain, GradientAndHessianMatchFiniteDifferences) {
  const Terrain t{WorldConfig{}};
  const double h = 1e-4;
  for (double x = -60; x <= 60; x += 13.7)
    for (double y = -45; y <= 45; y += 11.3) {
      const Eigen::Vector2d g = t.gradient(x, y);
      EXPECT_NEAR(g.x(), (t.height(x + h, y) - t.height(x - h, y)) / (2 * h), 1e-8);
      EXPECT_NEAR(g.y(), (t.height(x, y + h) - t.height(x, y - h)) / (2 * h), 1e-8);
      const Eigen::Matrix2d hs = t.hessian(x, y);
      const Eigen::Vector2d gx = (t.gradient(x + h, y) - t.gradient(x - h, y)) / (2 * h);
      const Eigen::Vector2d gy = (t.gradient(x, y + h) - t.gradient(x, y - h)) / (2 * h);
      EXPECT_NEAR(hs(0, 0), gx.x(), 1e-8);
      EXPECT_NEAR(hs(1, 0), gx.y(), 1e-8);
      EXPECT_NEAR(hs(0, 1), gy.x(), 1e-8);
      EXPECT_NEAR(hs(1, 1), gy.y(), 1e-8);
    }
}

TEST(Terrain, IsZeroAtOriginGentleAndNotFlat) {
  const Terrain t{WorldConfig{}};
  EXPECT_NEAR(t.height(0, 0), 0.0, 1e-15);
  EXPECT_LE(t.max_slope(), std::tan(5.0 * M_PI / 180.0));
  double lo = 1e9, hi = -1e9;
  for (double x = -60; x <= 60; x += 1)
    for (double y = -45; y <= 45; y += 1) {
      lo = std::min(lo, t.height(x, y));
      hi = std::max(hi, t.height(x, y));
      EXPECT_LE(t.gradient(x, y).norm(), t.max_slope() + 1e-12);
    }
  EXPECT_GT(hi - lo, 0.4);  // relief of the order of the 0.5 m total amplitude
  EXPECT_LT(hi - lo, 1.0 + 1e-9);
}

TEST(Terrain, DisabledIsFlat) {
  WorldConfig w;
  w.terrain_enabled = false;
  const Terrain t{w};
  EXPECT_EQ(t.height(12.0, -7.0), 0.0);
  EXPECT_EQ(t.gradient(12.0, -7.0).norm(), 0.0);
  EXPECT_EQ(t.hessian(12.0, -7.0).norm(), 0.0);
}

}  // namespace
}  // namespace nr5g::sim
