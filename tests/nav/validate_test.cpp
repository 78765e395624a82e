// The kernel's one input validation (nav/validate.hpp): every reason a
// sample is refused, for each sample type, and the stamp order rule.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "nr5g/nav/validate.hpp"

namespace nav = nr5g::nav;
using nav::Reason;

namespace {
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

TEST(Validate, ImuNeedsFiniteForceAndRate) {
  nav::ImuSample imu;
  EXPECT_FALSE(nav::invalid(imu));
  imu.w_B.y() = kNan;
  EXPECT_EQ(nav::invalid(imu), Reason::NonFinite);
  imu.w_B.y() = 0.0;
  imu.f_B.z() = kInf;
  EXPECT_EQ(nav::invalid(imu), Reason::NonFinite);
}

TEST(Validate, OdometryNeedsAPositiveFiniteSigma) {
  nav::OdomSample odom;
  odom.v_sigma_mps = 0.05;
  EXPECT_FALSE(nav::invalid(odom));
  odom.v_sigma_mps = 0.0;
  EXPECT_EQ(nav::invalid(odom), Reason::BadCovariance);
  odom.v_sigma_mps = kNan;
  EXPECT_EQ(nav::invalid(odom), Reason::NonFinite);
  odom.v_sigma_mps = 0.05;
  odom.v_B.x() = kInf;
  EXPECT_EQ(nav::invalid(odom), Reason::NonFinite);
}

TEST(Validate, AFixNeedsASymmetricPositiveDefiniteCovariance) {
  nav::PositionFix fix;
  fix.cov = Eigen::Matrix3d::Identity() * 0.01;
  EXPECT_FALSE(nav::invalid(fix, false));
  fix.cov(0, 1) = 0.005;  // not symmetric
  EXPECT_EQ(nav::invalid(fix, false), Reason::BadCovariance);
  fix.cov(1, 0) = 0.005;
  EXPECT_FALSE(nav::invalid(fix, false));
  fix.cov(2, 2) = -1.0;  // indefinite in z ...
  EXPECT_EQ(nav::invalid(fix, false), Reason::BadCovariance);
  EXPECT_FALSE(nav::invalid(fix, true)) << "... which a planar fix does not measure";
  fix.p_inW.z() = kNan;
  EXPECT_FALSE(nav::invalid(fix, true));
  EXPECT_EQ(nav::invalid(fix, false), Reason::NonFinite);
  fix.cov(0, 0) = kNan;
  EXPECT_EQ(nav::invalid(fix, true), Reason::NonFinite);
}

TEST(Validate, ARangeNeedsAFiniteValueAnchorAndPositiveSigma) {
  nav::RangeMeasurement r;
  r.range_m = 120.0;
  r.sigma_m = 0.3;
  EXPECT_FALSE(nav::invalid(r));
  r.sigma_m = -0.3;
  EXPECT_EQ(nav::invalid(r), Reason::BadCovariance);
  r.sigma_m = 0.3;
  r.p_GinW.x() = kNan;
  EXPECT_EQ(nav::invalid(r), Reason::NonFinite);
  r.p_GinW.x() = 0.0;
  r.range_m = kInf;
  EXPECT_EQ(nav::invalid(r), Reason::NonFinite);
}

TEST(Validate, StampOrderAdmitsOnlyNewerStamps) {
  nav::StampOrder order;
  EXPECT_TRUE(order.newer(-5));
  EXPECT_TRUE(order.admit(-5)) << "any first stamp, also one before the scenario start";
  EXPECT_TRUE(order.admit(10));
  EXPECT_FALSE(order.admit(10)) << "a duplicate";
  EXPECT_FALSE(order.admit(9)) << "late";
  EXPECT_FALSE(order.newer(10));
  EXPECT_EQ(order.last(), 10);
  EXPECT_TRUE(order.admit(11));
}
