#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "nr5g/evaluator/tum.hpp"

using nr5g::eval::TumPose;

TEST(Tum, RoundTripsPosesAndStamps) {
  const std::string path = testing::TempDir() + "/tum_rt/a/b/track.tum";
  std::filesystem::remove_all(testing::TempDir() + "/tum_rt");
  {
    nr5g::eval::TumWriter w(path);
    w.write({5'000'000, {1.25, -2.5, 0.125}, Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()))});
    w.write({1'234'567'891, {0, 0, 0}, Eigen::Quaterniond::Identity()});
    EXPECT_FALSE(std::filesystem::exists(path)) << "file must appear only when complete";
  }
  const auto poses = nr5g::eval::read_tum(path);
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[0].stamp_ns, 5'000'000);
  EXPECT_EQ(poses[1].stamp_ns, 1'234'567'891);
  EXPECT_NEAR(poses[0].p.x(), 1.25, 1e-9);
  EXPECT_NEAR(poses[0].q.angularDistance(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()))), 0.0,
              1e-8);
}

TEST(Tum, MalformedLineNamesFileAndLine) {
  const std::string path = testing::TempDir() + "/bad.tum";
  std::ofstream(path) << "0 1 2 3 0 0 0 1\n0.1 1 2\n";
  try {
    nr5g::eval::read_tum(path);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.tum:2"), std::string::npos) << e.what();
  }
}

TEST(Tum, NonFinitePositionsAreReadNotRejected) {
  // A diverged estimator writes "nan": the report must score it (health.hpp), not stop.
  const std::string path = testing::TempDir() + "/nan.tum";
  std::ofstream(path) << "0.5 nan -nan 1 0 0 0 1\n0.6 inf 2 3 0 0 0 1\n";
  const auto poses = nr5g::eval::read_tum(path);
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[0].stamp_ns, 500'000'000);
  EXPECT_TRUE(std::isnan(poses[0].p.x()));
  EXPECT_TRUE(std::isnan(poses[0].p.y()));
  EXPECT_TRUE(std::isinf(poses[1].p.x()));
  std::ofstream(path) << "nan 1 2 3 0 0 0 1\n";
  EXPECT_THROW(nr5g::eval::read_tum(path), std::runtime_error);
}
