// The generic GA (nr5g/common/genetic.hpp): a 2D minimisation with a disc
// projection stays inside. ue_receiver's GA fix on it: tests/ue_receiver.
#include <gtest/gtest.h>

#include "nr5g/common/genetic.hpp"

using namespace nr5g;

TEST(Genetic, MinimisesInsideADiscWithProjection) {
  std::mt19937_64 rng(1);
  const Eigen::Vector2d c(3, 4), target(30, 4);  // the optimum outside the disc of radius 10
  auto project = [&](const Eigen::Vector2d& v) -> Eigen::Vector2d {
    const Eigen::Vector2d d = v - c;
    return d.norm() > 10 ? Eigen::Vector2d(c + d * (10 / d.norm())) : v;
  };
  opt::GeneticParams p;
  p.generations = 40;
  const auto r =
      opt::minimize_genetic<2>([&](const Eigen::Vector2d& x) { return (x - target).squaredNorm(); },
                               Eigen::Vector2d(c.array() - 10), Eigen::Vector2d(c.array() + 10), p, rng, project);
  ASSERT_TRUE(r.ok);
  EXPECT_LE((r.x - c).norm(), 10 + 1e-9);
  EXPECT_NEAR(r.x.x(), 13.0, 0.05);
  EXPECT_NEAR(r.x.y(), 4.0, 0.5);
}
