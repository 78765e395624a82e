#include "nr5g/robot_sim/trajectory.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "test_util.hpp"

namespace nr5g::sim {
namespace {

constexpr time::Ns kStep = 10'000'000;  // 100 Hz scan

const Trajectory& default_trajectory() {
  static const Trajectory t{RobotSimConfig{}};
  return t;
}

TEST(Trajectory, StartsAtOriginFacingEastAndStaysInField) {
  const Trajectory& tr = default_trajectory();
  const TruthSample s0 = tr.at(0);
  EXPECT_LT(s0.p_BinW.norm(), 1e-12);
  const Eigen::Vector3d x_b = s0.q_BtoW * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::atan2(x_b.y(), x_b.x()), 0.0, 1e-12);  // heading +x
  const WorldConfig w;
  for (time::Ns t = 0; t <= tr.duration_ns(); t += kStep) {
    const Eigen::Vector3d p = tr.at(t).p_BinW;
    ASSERT_GE(p.x(), w.field_x_min_m + 3.0) << "t=" << time::to_sec(t);
    ASSERT_LE(p.x(), w.field_x_max_m - 3.0) << "t=" << time::to_sec(t);
    ASSERT_GE(p.y(), w.field_y_min_m + 3.0) << "t=" << time::to_sec(t);
    ASSERT_LE(p.y(), w.field_y_max_m - 3.0) << "t=" << time::to_sec(t);
  }
}

TEST(Trajectory, LengthAndDurationAreInRange) {
  const Trajectory& tr = default_trajectory();
  EXPECT_GE(tr.length_m(), 400.0);
  EXPECT_LE(tr.length_m(), 600.0);
  // At most 1 m/s plus the still periods (5 s + 2 s).
  EXPECT_GT(time::to_sec(tr.duration_ns()), tr.length_m() / 1.0 + 7.0);
  EXPECT_LT(time::to_sec(tr.duration_ns()), 1.3 * tr.length_m() + 7.0);
  // The path integration closes on the polyline's end point (barn_x_min / 6, -3).
  const PlanarPath::Point end = tr.path().at(tr.length_m());
  EXPECT_NEAR(end.p.x(), -1.0, 1e-9);
  EXPECT_NEAR(end.p.y(), -3.0, 1e-9);
  EXPECT_LT(tr.at(tr.duration_ns()).p_BinW.head<2>().norm(), 5.0);  // ends near the origin
  std::printf("[ info ] length %.2f m, duration %.2f s, split %.2f s\n", tr.length_m(), time::to_sec(tr.duration_ns()),
              time::to_sec(tr.split_ns()));
}

TEST(Trajectory, SpeedAndAccelerationRespectLimits) {
  const Trajectory& tr = default_trajectory();
  const TrajectoryConfig c;
  double max_v = 0, max_lon = 0, max_lat = 0;
  for (time::Ns t = 0; t <= tr.duration_ns(); t += kStep / 2) {
    const TruthSample s = tr.at(t);
    const Eigen::Vector2d v = s.v_BinW.head<2>();
    const double sp = v.norm();
    max_v = std::max(max_v, sp);
    // Horizontal acceleration split along and across the direction of travel.
    const Eigen::Vector3d x_b = s.q_BtoW * Eigen::Vector3d::UnitX();
    const Eigen::Vector2d tan = x_b.head<2>().normalized();
    const Eigen::Vector2d a = s.a_BinW.head<2>();
    max_lon = std::max(max_lon, std::abs(a.dot(tan)));
    max_lat = std::max(max_lat, std::abs(tan.x() * a.y() - tan.y() * a.x()));
    // Total acceleration stays small (no spikes from the geometry).
    ASSERT_LT(s.a_BinW.norm(), 1.0) << "t=" << time::to_sec(t);
    // Planar speed limit; the 3D speed is larger by sqrt(1 + slope^2) <= 0.3 %.
    ASSERT_LE(s.v_BinW.norm(), c.max_speed_mps * 1.003);
  }
  EXPECT_LE(max_v, c.max_speed_mps + 1e-9);
  EXPECT_GT(max_v, 0.99 * c.max_speed_mps);
  EXPECT_LE(max_lon, c.max_accel_mps2 + 1e-9);
  EXPECT_LE(max_lat, c.max_lateral_accel_mps2);
  EXPECT_GT(max_lat, 0.85 * c.max_lateral_accel_mps2);  // tight corners come close
  std::printf("[ info ] max planar speed %.4f m/s, longitudinal %.4f m/s^2, lateral %.4f m/s^2\n", max_v, max_lon,
              max_lat);
}

TEST(Trajectory, StandsStillAtStartAndEnd) {
  const Trajectory& tr = default_trajectory();
  for (time::Ns t = 0; t < time::from_sec(5.0); t += kStep) {
    EXPECT_EQ(tr.at(t).v_BinW.norm(), 0.0);
    EXPECT_EQ(tr.at(t).w_BinB.norm(), 0.0);
  }
  for (time::Ns t = tr.duration_ns() - time::from_sec(1.99); t <= tr.duration_ns(); t += kStep)
    EXPECT_EQ(tr.at(t).v_BinW.norm(), 0.0);
  EXPECT_GT(tr.at(time::from_sec(6.0)).v_BinW.norm(), 0.1);
}

TEST(Trajectory, HasReliefRollAndPitch) {
  const Trajectory& tr = default_trajectory();
  double z_lo = 1e9, z_hi = -1e9, max_roll = 0, max_pitch = 0;
  for (time::Ns t = 0; t <= tr.duration_ns(); t += kStep) {
    const TruthSample s = tr.at(t);
    z_lo = std::min(z_lo, s.p_BinW.z());
    z_hi = std::max(z_hi, s.p_BinW.z());
    const Eigen::Matrix3d r = s.q_BtoW.toRotationMatrix();
    max_pitch = std::max(max_pitch, std::abs(std::asin(r(2, 0))));
    max_roll = std::max(max_roll, std::abs(std::asin(r(2, 1))));
  }
  const double deg = M_PI / 180.0;
  EXPECT_GT(z_hi - z_lo, 0.3);
  EXPECT_GT(max_roll, 1.0 * deg);
  EXPECT_GT(max_pitch, 1.0 * deg);
  EXPECT_LT(max_roll, 5.0 * deg);
  EXPECT_LT(max_pitch, 5.0 * deg);
}

TEST(Trajectory, VisitsBothHalvesAndSplitsWhenLeavingTheBarnWestwards) {
  const Trajectory& tr = default_trajectory();
  double x_lo = 1e9, x_hi = -1e9;
  time::Ns first_left = -1;
  for (time::Ns t = 0; t <= tr.duration_ns(); t += kStep) {
    const double x = tr.at(t).p_BinW.x();
    x_lo = std::min(x_lo, x);
    x_hi = std::max(x_hi, x);
    if (first_left < 0 && x < -6.0) first_left = t;
  }
  EXPECT_GT(x_hi, 45.0);
  EXPECT_LT(x_lo, -45.0);
  // split_ns: the first time x < barn_x_min (-6 m), to the nanosecond.
  EXPECT_LT(tr.at(tr.split_ns()).p_BinW.x(), -6.0);
  EXPECT_GE(tr.at(tr.split_ns() - 1000).p_BinW.x(), -6.0);
  EXPECT_LE(tr.split_ns(), first_left);
  EXPECT_GT(tr.split_ns(), first_left - kStep);
  // Roughly half way: the right loop is the prior segment, the left the post.
  const double frac = static_cast<double>(tr.split_ns()) / static_cast<double>(tr.duration_ns());
  EXPECT_GT(frac, 0.4);
  EXPECT_LT(frac, 0.65);
}

TEST(Trajectory, BodyVelocityIsForwardOnly) {
  const Trajectory& tr = default_trajectory();
  for (time::Ns t = 0; t <= tr.duration_ns(); t += kStep) {
    const TruthSample s = tr.at(t);
    const Eigen::Vector3d v_b = s.q_BtoW.conjugate() * s.v_BinW;
    ASSERT_NEAR(v_b.y(), 0.0, 1e-12);
    ASSERT_NEAR(v_b.z(), 0.0, 1e-12);
    ASSERT_GE(v_b.x(), 0.0);
  }
}

TEST(Trajectory, AngularRateMatchesRotationFiniteDifference) {
  const Trajectory& tr = default_trajectory();
  const time::Ns eps = 100'000;  // 1e-4 s
  double worst = 0;
  for (time::Ns t = eps; t < tr.duration_ns() - eps; t += 7 * kStep) {
    const Eigen::Matrix3d r0 = tr.at(t - eps).q_BtoW.toRotationMatrix();
    const Eigen::Matrix3d r1 = tr.at(t + eps).q_BtoW.toRotationMatrix();
    const Eigen::Vector3d w_fd = test::log_so3(r0.transpose() * r1) / (2.0 * time::to_sec(eps));
    worst = std::max(worst, (w_fd - tr.at(t).w_BinB).norm());
  }
  EXPECT_LT(worst, 1e-6);
}

TEST(Trajectory, VelocityAndAccelerationMatchFiniteDifferences) {
  const Trajectory& tr = default_trajectory();
  const time::Ns eps = 100'000;  // 1e-4 s
  const double h = time::to_sec(eps);
  int n = 0, a_ok = 0;
  double worst_v = 0;
  for (time::Ns t = eps; t < tr.duration_ns() - eps; t += 3 * kStep + 1234) {
    const TruthSample m = tr.at(t - eps), s = tr.at(t), p = tr.at(t + eps);
    worst_v = std::max(worst_v, ((p.p_BinW - m.p_BinW) / (2 * h) - s.v_BinW).norm());
    // s(t) has piecewise-constant acceleration: a difference across a knot
    // averages two values, so allow rare misses but no large ones.
    const double ea = ((p.v_BinW - m.v_BinW) / (2 * h) - s.a_BinW).norm();
    ASSERT_LT(ea, 0.6) << "t=" << time::to_sec(t);
    ++n;
    if (ea < 1e-5) ++a_ok;
  }
  EXPECT_LT(worst_v, 1e-4);
  EXPECT_GT(a_ok, 0.95 * n);
}

}  // namespace
}  // namespace nr5g::sim
