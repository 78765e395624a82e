#include "nr5g/robot_sim/sim_source.hpp"

#include <chrono>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "nr5g/robot_sim/trajectory.hpp"

namespace nr5g::sim {
namespace {

std::vector<SensorEvent> drain(SensorSource& src, time::Ns until = INT64_MAX) {
  std::vector<SensorEvent> out;
  while (auto e = src.next()) {
    if (stamp_of(*e) > until) break;
    out.push_back(*e);
  }
  return out;
}

bool same_bits(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0;
}

bool identical(const SensorEvent& a, const SensorEvent& b) {
  if (a.index() != b.index() || stamp_of(a) != stamp_of(b)) return false;
  if (const auto* t = std::get_if<TruthSample>(&a)) {
    const auto& u = std::get<TruthSample>(b);
    return same_bits(t->p_BinW, u.p_BinW) && t->q_BtoW.coeffs() == u.q_BtoW.coeffs() &&
           same_bits(t->v_BinW, u.v_BinW) && same_bits(t->w_BinB, u.w_BinB) && same_bits(t->a_BinW, u.a_BinW);
  }
  if (const auto* m = std::get_if<ImuSample>(&a)) {
    const auto& n = std::get<ImuSample>(b);
    return same_bits(m->f_B, n.f_B) && same_bits(m->w_B, n.w_B);
  }
  const auto& o = std::get<OdomSample>(a);
  const auto& p = std::get<OdomSample>(b);
  return same_bits(o.v_B, p.v_B) && same_bits(o.w_B, p.w_B) && o.v_sigma_mps == p.v_sigma_mps &&
         o.w_sigma_radps == p.w_sigma_radps;
}

TEST(SimSource, EventsAreTimeOrderedTruthImuOdomOnTiesAtConfiguredRates) {
  const RobotSimConfig cfg;
  auto src = make_sim_source(cfg);
  const std::vector<SensorEvent> ev = drain(*src);
  const Trajectory tr(cfg);
  std::size_t count[3] = {0, 0, 0};
  for (std::size_t i = 0; i < ev.size(); ++i) {
    ++count[ev[i].index()];
    if (i == 0) continue;
    ASSERT_LE(stamp_of(ev[i - 1]), stamp_of(ev[i]));
    if (stamp_of(ev[i - 1]) == stamp_of(ev[i])) {
      ASSERT_LT(ev[i - 1].index(), ev[i].index());
    }
  }
  const time::Ns d = tr.duration_ns();
  EXPECT_EQ(count[0], static_cast<std::size_t>(d / cfg.ground_truth.period_ns() + 1));
  EXPECT_EQ(count[1], static_cast<std::size_t>(d / cfg.imu.period_ns() + 1));
  EXPECT_EQ(count[2], static_cast<std::size_t>(d / cfg.wheel_odom.period_ns() + 1));
  EXPECT_EQ(stamp_of(ev.front()), 0);
  EXPECT_EQ(cfg.imu.period_ns(), 5'000'000);
  EXPECT_EQ(cfg.wheel_odom.period_ns(), 20'000'000);
}

TEST(SimSource, SameSeedGivesBitIdenticalEvents) {
  const RobotSimConfig cfg;
  auto a = make_sim_source(cfg), b = make_sim_source(cfg);
  const time::Ns until = time::from_sec(60.0);
  const auto ea = drain(*a, until), eb = drain(*b, until);
  ASSERT_EQ(ea.size(), eb.size());
  for (std::size_t i = 0; i < ea.size(); ++i) ASSERT_TRUE(identical(ea[i], eb[i])) << "event " << i;
}

TEST(SimSource, DifferentSeedsGiveDifferentNoise) {
  RobotSimConfig c1, c2;
  c2.seed = 2;
  auto a = make_sim_source(c1), b = make_sim_source(c2);
  const time::Ns until = time::from_sec(2.0);
  const auto ea = drain(*a, until), eb = drain(*b, until);
  ASSERT_EQ(ea.size(), eb.size());
  int same_imu = 0, same_odom = 0, truth = 0;
  for (std::size_t i = 0; i < ea.size(); ++i) {
    if (ea[i].index() == 0) truth += identical(ea[i], eb[i]) ? 1 : 0;
    if (ea[i].index() == 1) same_imu += identical(ea[i], eb[i]) ? 1 : 0;
    if (ea[i].index() == 2) same_odom += identical(ea[i], eb[i]) ? 1 : 0;
  }
  EXPECT_EQ(same_imu, 0);
  EXPECT_EQ(same_odom, 0);
  EXPECT_EQ(truth, 401);  // the world itself does not depend on the seed
}

TEST(SimSource, SensorStreamsAreIndependent) {
  // Changing the odometry model must not change the IMU noise (separate streams).
  RobotSimConfig c1, c2;
  c2.wheel_odom.rate_hz = 25.0;
  c2.wheel_odom.v_noise_mps = 0.1;
  auto a = make_sim_source(c1), b = make_sim_source(c2);
  std::vector<ImuSample> ia, ib;
  for (auto& [src, out] : {std::pair{a.get(), &ia}, std::pair{b.get(), &ib}}) {
    while (auto e = src->next()) {
      if (stamp_of(*e) > time::from_sec(10.0)) break;
      if (const auto* m = std::get_if<ImuSample>(&*e)) out->push_back(*m);
    }
  }
  ASSERT_EQ(ia.size(), ib.size());
  for (std::size_t i = 0; i < ia.size(); ++i) {
    ASSERT_TRUE(same_bits(ia[i].f_B, ib[i].f_B));
    ASSERT_TRUE(same_bits(ia[i].w_B, ib[i].w_B));
  }
}

TEST(SimSource, FullRunGeneratesInUnderTwoSeconds) {
  const auto t0 = std::chrono::steady_clock::now();
  auto src = make_sim_source(RobotSimConfig{});
  std::size_t n = 0;
  time::Ns last = 0;
  while (auto e = src->next()) {
    ++n;
    last = stamp_of(*e);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("[ info ] full run: %zu events over %.1f s of scenario time in %.3f s wall\n", n, time::to_sec(last),
              wall);
  EXPECT_LT(wall, 2.0);
}

}  // namespace
}  // namespace nr5g::sim
