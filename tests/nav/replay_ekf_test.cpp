// ReplayEkf: late, dropped and bursty 5G fixes (issue 13), and the Ekf's
// health states. The synthetic stream of synthetic.hpp, with the fixes
// delivered late / dropped / in bursts; the IMU and odometry on time.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "nr5g/nav/ekf.hpp"
#include "nr5g/nav/replay_ekf.hpp"
#include "nr5g/nav/so3.hpp"
#include "synthetic.hpp"

namespace nr5g {
namespace {

using namespace nav;

struct Delivery {
  double fix_delay_s = 0.0;    ///< every fix arrives this late
  double drop_fraction = 0.0;  ///< fixes dropped at random
  int burst = 0;               ///< > 0: fixes arrive in groups of this many, with the group's last
  double jump_at_s = -1.0;     ///< fixes from then on shifted by jump_m in x, for good
  double jump_m = 0.0;
  double stop_at_s = -1.0;    ///< no fixes from then on
  double odom_delay_s = 0.0;  ///< every odometry sample arrives this late
};

/// One event of the synthetic stream with its arrival time.
struct Event {
  time::Ns arrive;
  uint64_t order;
  int kind;  // 0 imu, 1 odom, 2 fix
  nav::ImuSample imu;
  nav::OdomSample odom;
  PositionFix fix;
};

struct Feed {
  std::vector<Event> events;                  ///< in arrival order
  std::map<time::Ns, Eigen::Vector3d> truth;  ///< p_BinW by stamp
};

Feed make_stream(uint64_t seed, double duration_s, const Delivery& d) {
  Feed s;
  test::SynthOptions o;
  o.seed = seed;
  o.duration_s = duration_s;
  std::mt19937_64 rng(seed + 99), drop_rng(seed + 5);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  uint64_t order = 0;
  std::vector<std::size_t> group;  // fixes of the current burst
  test::SynthSink sink;
  sink.truth = [&](const sim::TruthSample& t) { s.truth[t.stamp_ns] = t.p_BinW; };
  sink.imu = [&](const nav::ImuSample& x) {
    Event e{x.stamp_ns, order++, 0, x, {}, {}};
    s.events.push_back(e);
  };
  sink.odom = [&](const nav::OdomSample& x) {
    Event e{x.stamp_ns + time::from_sec(d.odom_delay_s) + (d.odom_delay_s > 0.0 ? 1 : 0), order++, 1, {}, x, {}};
    s.events.push_back(e);
  };
  sink.ranges = [&](const RangeEpoch& ep, const Eigen::Vector3d& pA) {
    PositionFix f = test::noisy_fix(ep.stamp_ns, pA, rng, n01);  // same noise whatever is dropped
    const double ts = time::to_sec(ep.stamp_ns);
    if (u01(drop_rng) < d.drop_fraction) return;
    if (d.stop_at_s >= 0.0 && ts >= d.stop_at_s) return;
    if (d.jump_at_s >= 0.0 && ts >= d.jump_at_s) f.p_inW.x() += d.jump_m;
    // after the IMU sample of the arrival time (+1 ns), before the next
    Event e{ep.stamp_ns + time::from_sec(d.fix_delay_s) + (d.fix_delay_s > 0.0 ? 1 : 0), order++, 2, {}, {}, f};
    s.events.push_back(e);
    if (d.burst > 0) {
      group.push_back(s.events.size() - 1);
      if (static_cast<int>(group.size()) == d.burst) {
        for (std::size_t k : group) s.events[k].arrive = ep.stamp_ns + 1;
        group.clear();
      }
    }
  };
  test::run_synthetic(o, sink);
  std::stable_sort(s.events.begin(), s.events.end(), [](const Event& a, const Event& b) {
    return a.arrive != b.arrive ? a.arrive < b.arrive : a.order < b.order;
  });
  return s;
}

struct Result {
  double rmse_2d = 0.0;  ///< of the published (latest-IMU) pose, after score_after_s
  std::size_t n = 0;
  double heading_at_s = -1.0;
  NavState x;
  Mat15 P;
  Counters counters;
  EkfHealth health = EkfHealth::Initialising;
  ReplayStats stats;
  double cpu_s = 0.0;  ///< wall time spent in the filter calls
};

/// Runs a filter (ReplayEkf or Ekf) over the stream; `on_imu` sees it after each IMU sample.
template <typename F>
Result run(F& ekf, const Feed& s, double score_after_s = 15.0,
           const std::function<void(const F&, time::Ns)>& on_imu = {}) {
  Result r;
  double se = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  for (const Event& e : s.events) {
    if (e.kind == 0) {
      ekf.process_imu(e.imu);
      if (r.heading_at_s < 0.0 && ekf.heading_initialised()) r.heading_at_s = time::to_sec(e.imu.stamp_ns);
      if (on_imu) on_imu(ekf, e.imu.stamp_ns);
      const auto it = s.truth.find(e.imu.stamp_ns);
      if (time::to_sec(e.imu.stamp_ns) > score_after_s && it != s.truth.end()) {
        se += (ekf.nav().p_BinW - it->second).template head<2>().squaredNorm();
        ++r.n;
      }
    } else if (e.kind == 1) {
      ekf.process_odom(e.odom);
    } else {
      ekf.process_fix(e.fix);
    }
  }
  r.cpu_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.rmse_2d = std::sqrt(se / static_cast<double>(std::max<std::size_t>(r.n, 1)));
  r.x = ekf.nav();
  r.P = ekf.covariance();
  r.counters = ekf.counters();
  r.health = ekf.health();
  return r;
}

Result run_replay(const Feed& s, EkfConfig cfg = EkfConfig{}) {
  ReplayEkf ekf(cfg);
  Result r = run(ekf, s);
  r.stats = ekf.replay_stats();
  return r;
}

void expect_same_final_state(const Result& a, const Result& b) {
  EXPECT_EQ(a.x.R_BtoW, b.x.R_BtoW);
  EXPECT_EQ(a.x.p_BinW, b.x.p_BinW);
  EXPECT_EQ(a.x.v_BinW, b.x.v_BinW);
  EXPECT_EQ(a.x.b_g, b.x.b_g);
  EXPECT_EQ(a.x.b_a, b.x.b_a);
  EXPECT_EQ(a.P, b.P);
  EXPECT_TRUE(a.counters == b.counters) << a.counters.summary() << "\n vs " << b.counters.summary();
  EXPECT_EQ(a.health, b.health);
}

constexpr uint64_t kSeed = 11;
constexpr double kDuration = 40.0;

// On time (each fix right after the IMU sample of its stamp), the ReplayEkf
// is the Ekf: same calls in the same order, no replay.
TEST(ReplayEkf, OnTimeIsThePlainEkf) {
  const Feed s = make_stream(kSeed, kDuration, {});
  Ekf plain(EkfConfig{});
  const Result a = run(plain, s);
  const Result b = run_replay(s);
  expect_same_final_state(a, b);
  EXPECT_EQ(a.rmse_2d, b.rmse_2d);
  EXPECT_EQ(b.stats.replays, 0u);
}

// The key property: fixes that all arrive 0.3 s or 1 s late end in the very
// state of the on-time run (bit-identical), with the same counters (each
// input counted once although it is re-run on every replay). The published
// pose lags the fixes meanwhile: its RMSE is a measured factor above.
TEST(ReplayEkf, LateFixesEndBitIdenticalToOnTime) {
  const Result on_time = run_replay(make_stream(kSeed, kDuration, {}));
  ASSERT_GT(on_time.heading_at_s, 0.0);
  std::printf("on time: 2D RMSE %.4f m, heading at %.2f s; %s\n", on_time.rmse_2d, on_time.heading_at_s,
              on_time.counters.summary().c_str());
  for (const double delay : {0.3, 1.0}) {
    Delivery d;
    d.fix_delay_s = delay;
    const Result late = run_replay(make_stream(kSeed, kDuration, d));
    const double ratio = late.rmse_2d / on_time.rmse_2d;
    const double us_per_replay = 1e6 * (late.cpu_s - on_time.cpu_s) / static_cast<double>(late.stats.replays);
    std::printf(
        "fixes %.1f s late: 2D RMSE %.4f m (%.2fx on time), heading at %.2f s; %lu replays, %.1f IMU + %.1f "
        "inputs re-run per replay, ~%.0f us extra per replay\n",
        delay, late.rmse_2d, ratio, late.heading_at_s, static_cast<unsigned long>(late.stats.replays),
        static_cast<double>(late.stats.replayed_imu) / static_cast<double>(late.stats.replays),
        static_cast<double>(late.stats.replayed_measurements) / static_cast<double>(late.stats.replays), us_per_replay);
    SCOPED_TRACE(delay);
    expect_same_final_state(on_time, late);
    EXPECT_EQ(late.counters.get(Stream::Fix, Reason::TooOld), 0u);
    // the published state gets the heading when the fix that gives it arrives
    EXPECT_NEAR(late.heading_at_s, on_time.heading_at_s + delay, 0.006);
    EXPECT_GT(late.stats.replays, 900u);  // one per fix
    // measured: 1.28x (0.3 s), 2.31x (1 s): the published pose is predicted over the delay
    EXPECT_LT(ratio, delay < 0.5 ? 1.5 : 2.7);
  }
}

// Odometry late too (0.3 s), and the fixes 1 s: the same final state.
TEST(ReplayEkf, LateOdometryAndFixesEndBitIdenticalToOnTime) {
  const Result on_time = run_replay(make_stream(kSeed, kDuration, {}));
  Delivery d;
  d.fix_delay_s = 1.0;
  d.odom_delay_s = 0.3;
  const Result late = run_replay(make_stream(kSeed, kDuration, d));
  std::printf("fixes 1 s, odometry 0.3 s late: 2D RMSE %.4f m (%.2fx on time), %lu replays\n", late.rmse_2d,
              late.rmse_2d / on_time.rmse_2d, static_cast<unsigned long>(late.stats.replays));
  expect_same_final_state(on_time, late);
}

// What issue 13 saw: the plain Ekf drops fixes 0.3 s late as TooOld (its
// extrapolation limit is 0.2 s), never gets a heading, and must then say
// so: coasting, then diverged (not valid) once its sigma passes the bound.
TEST(ReplayEkf, PlainEkfWithLateFixesSaysItIsNotValid) {
  Delivery d;
  d.fix_delay_s = 0.3;
  const Feed s = make_stream(kSeed, kDuration, d);
  Ekf plain(EkfConfig{});
  bool saw_coasting = false, saw_diverged = false, valid_while_diverged = false;
  std::vector<std::pair<EkfHealth, double>> changes;
  const Result r = run<Ekf>(plain, s, 15.0, [&](const Ekf& e, time::Ns t) {
    const EkfHealth h = e.health();
    if (changes.empty() || changes.back().first != h) {
      changes.emplace_back(h, time::to_sec(t));
      std::printf("  %s from %.3f s: %s\n", to_string(h), time::to_sec(t), e.health_reason().c_str());
    }
    if (h == EkfHealth::Diverged) valid_while_diverged |= e.state().valid;
  });
  for (const auto& c : changes) {
    saw_coasting |= c.first == EkfHealth::Coasting;
    saw_diverged |= c.first == EkfHealth::Diverged;
  }
  std::printf("plain Ekf, fixes 0.3 s late: %s\n", r.counters.summary().c_str());
  EXPECT_FALSE(plain.heading_initialised());
  EXPECT_GT(r.counters.get(Stream::Fix, Reason::TooOld), 900u);
  EXPECT_TRUE(saw_coasting);
  EXPECT_TRUE(saw_diverged);
  EXPECT_FALSE(valid_while_diverged);
  EXPECT_EQ(changes.back().first, EkfHealth::Diverged);  // at the last IMU sample
}

// Sparse fixes: half of them dropped at random. Still initialises (heading
// included) and converges; RMSE a measured factor of the full-rate run.
TEST(ReplayEkf, HalfTheFixesDropped) {
  const Result full = run_replay(make_stream(kSeed, kDuration, {}));
  for (const double delay : {0.0, 1.0}) {
    Delivery d;
    d.drop_fraction = 0.5;
    d.fix_delay_s = delay;
    const Result r = run_replay(make_stream(kSeed, kDuration, d));
    const double ratio = r.rmse_2d / full.rmse_2d;
    std::printf("50 %% dropped, %.1f s late: 2D RMSE %.4f m (%.2fx all on time), heading at %.2f s; %s\n", delay,
                r.rmse_2d, ratio, r.heading_at_s, r.counters.summary().c_str());
    SCOPED_TRACE(delay);
    ASSERT_GT(r.heading_at_s, 0.0);
    EXPECT_LT(r.heading_at_s, 9.0 + delay);  // measured: 7.17 s (7.01 s with all fixes)
    EXPECT_EQ(r.health, EkfHealth::Ok);
    EXPECT_NEAR(static_cast<double>(r.counters.accepted_of(Stream::Fix)), 500.0, 60.0);
    // measured: 1.41x on time, 3.01x 1 s late
    EXPECT_LT(ratio, delay == 0.0 ? 1.7 : 3.5);
  }
}

// Bursts: the fixes arrive ten at a time (the oldest 0.36 s late). One
// replay per burst (lazy), same final state as on time.
TEST(ReplayEkf, BurstsOfTenFixes) {
  const Result on_time = run_replay(make_stream(kSeed, kDuration, {}));
  Delivery d;
  d.burst = 10;
  const Result r = run_replay(make_stream(kSeed, kDuration, d));
  const double ratio = r.rmse_2d / on_time.rmse_2d;
  std::printf("bursts of 10: 2D RMSE %.4f m (%.2fx on time), %lu replays\n", r.rmse_2d, ratio,
              static_cast<unsigned long>(r.stats.replays));
  expect_same_final_state(on_time, r);
  EXPECT_LE(r.stats.replays, 1000u / 10u + 1u);  // one per burst
  // measured: 1.16x
  EXPECT_LT(ratio, 1.4);
}

// The window: 1.4 s late is replayed, 2 s late (beyond max_fix_latency_s =
// 1.5 s) is TooOld and changes nothing.
TEST(ReplayEkf, FixBeyondTheWindowIsTooOld) {
  const Feed s = make_stream(kSeed, 20.0, {});
  ReplayEkf ekf(EkfConfig{});
  run(ekf, s);
  ASSERT_TRUE(ekf.heading_initialised());
  const time::Ns head = ekf.stamp_ns();
  const Eigen::Vector3d pA = s.truth.rbegin()->second + Eigen::Vector3d(0, 0, 1);
  PositionFix f;
  f.cov = Eigen::Vector3d(0.0025, 0.0025, 0.25).asDiagonal();
  f.p_inW = pA;
  f.stamp_ns = head - time::from_sec(2.0) + 1'000'000;  // not on a 25 Hz epoch: no duplicate
  const NavState before = ekf.nav();
  const Counters c0 = ekf.counters();
  ekf.process_fix(f);
  EXPECT_EQ(ekf.counters().get(Stream::Fix, Reason::TooOld), c0.get(Stream::Fix, Reason::TooOld) + 1);
  EXPECT_EQ(ekf.nav().p_BinW, before.p_BinW);
  EXPECT_EQ(ekf.replay_stats().replays, 0u);
  // inside the window: replayed, and counted once (accepted or gated)
  f.stamp_ns = head - time::from_sec(1.4) + 1'000'000;
  ekf.process_fix(f);
  const Counters c1 = ekf.counters();
  EXPECT_EQ(ekf.replay_stats().replays, 1u);
  EXPECT_EQ(c1.accepted_of(Stream::Fix) + c1.get(Stream::Fix, Reason::Gated),
            c0.accepted_of(Stream::Fix) + c0.get(Stream::Fix, Reason::Gated) + 1);
  EXPECT_EQ(c1.accepted_of(Stream::Imu), c0.accepted_of(Stream::Imu));  // IMU re-run, not re-counted
  // the same stamp again: a duplicate
  ekf.process_fix(f);
  EXPECT_EQ(ekf.counters().get(Stream::Fix, Reason::OutOfOrder), c0.get(Stream::Fix, Reason::OutOfOrder) + 1);
  // ahead of the IMU: waits, not applied, not counted yet
  f.stamp_ns = head + 7'000'000;
  ekf.process_fix(f);
  EXPECT_EQ(ekf.waiting(), 1u);
  EXPECT_EQ(ekf.stamp_ns(), head);
}

// state_at: the state right after the fix of a past stamp, as the filter had
// it then (with everything received since re-run up to there).
TEST(ReplayEkf, StateAtAPastStampIsTheFilterThen) {
  const Feed s = make_stream(kSeed, 20.0, {});
  ReplayEkf ekf(EkfConfig{});
  PoseWithCov then;
  const time::Ns t = time::from_sec(19.005);  // an IMU stamp, no fix or odometry at it
  run<ReplayEkf>(ekf, s, 15.0, [&](const ReplayEkf& e, time::Ns now) {
    if (now == t) then = e.state();
  });
  ASSERT_TRUE(then.valid);
  const PoseWithCov p = ekf.state_at(t);
  EXPECT_EQ(p.stamp_ns, t);
  EXPECT_EQ(p.p_BinW, then.p_BinW);
  EXPECT_EQ(p.cov_p_theta, then.cov_p_theta);
  EXPECT_EQ(ekf.state_at(ekf.stamp_ns()).p_BinW, ekf.nav().p_BinW);
  EXPECT_FALSE(ekf.state_at(ekf.stamp_ns() - time::from_sec(1.6)).valid);  // before the window
}

// Health: ok while fixes come, coasting once they stop (still valid, flagged).
TEST(EkfHealth, CoastingWhenTheFixesStop) {
  Delivery d;
  d.stop_at_s = 20.0;
  const Feed s = make_stream(kSeed, 30.0, d);
  ReplayEkf ekf(EkfConfig{});
  std::map<EkfHealth, double> first;
  run<ReplayEkf>(ekf, s, 15.0, [&](const ReplayEkf& e, time::Ns t) {
    first.emplace(e.health(), time::to_sec(t));
    if (e.health() == EkfHealth::Coasting) {
      EXPECT_TRUE(e.state().valid);
      EXPECT_TRUE(e.state().coasting);
    }
  });
  for (const auto& [h, t] : first) std::printf("  %s from %.3f s\n", to_string(h), t);
  ASSERT_TRUE(first.count(EkfHealth::Ok));
  ASSERT_TRUE(first.count(EkfHealth::Coasting));
  EXPECT_LT(first[EkfHealth::Ok], 15.0);
  // the last fix is at 19.96 s; coast_after_s = 2 s
  EXPECT_NEAR(first[EkfHealth::Coasting], 19.96 + 2.0, 0.01);
  EXPECT_EQ(ekf.health(), EkfHealth::Coasting);
}

// Health: the fixes jump by 50 m for good. The filter gates them, says it
// diverged (not valid) after 5, re-anchors its position on them after 10
// (ForcedReset; the attitude is kept, it was not what was wrong) and is ok on
// the new track at once, without learning the heading again.
TEST(EkfHealth, DivergedThenRecoveredWhenTheFixesJump) {
  for (const double delay : {0.0, 1.0}) {
    SCOPED_TRACE(delay);
    Delivery d;
    d.jump_at_s = 20.0;
    d.jump_m = 50.0;
    d.fix_delay_s = delay;
    const Feed s = make_stream(kSeed, 40.0, d);
    ReplayEkf ekf(EkfConfig{});
    std::vector<std::pair<EkfHealth, double>> changes;
    bool valid_while_diverged = false;
    run<ReplayEkf>(ekf, s, 15.0, [&](const ReplayEkf& e, time::Ns t) {
      const EkfHealth h = e.health();
      if (changes.empty() || changes.back().first != h) changes.emplace_back(h, time::to_sec(t));
      if (h == EkfHealth::Diverged) valid_while_diverged |= e.state().valid;
    });
    for (const auto& [h, t] : changes) std::printf("  %.1f s late: %s from %.3f s\n", delay, to_string(h), t);
    std::printf("  %s\n", ekf.counters().summary().c_str());
    auto at = [&](EkfHealth h, double after) {
      for (const auto& [hh, t] : changes)
        if (hh == h && t >= after) return t;
      return -1.0;
    };
    const double diverged = at(EkfHealth::Diverged, 20.0);
    ASSERT_GT(diverged, 0.0);
    EXPECT_LT(diverged, 20.3 + delay);
    EXPECT_LT(at(EkfHealth::Initialising, diverged), 0.0) << "the heading is kept";
    const double ok = at(EkfHealth::Ok, diverged);
    ASSERT_GT(ok, 0.0);
    EXPECT_LT(ok, diverged + 0.3) << "five more fixes: re-anchored, then accepted";
    EXPECT_FALSE(valid_while_diverged);
    EXPECT_EQ(ekf.counters().get(Stream::Fix, Reason::ForcedReset), 1u);
    EXPECT_EQ(ekf.health(), EkfHealth::Ok);
    const Eigen::Vector3d shifted = s.truth.rbegin()->second + Eigen::Vector3d(50.0, 0, 0);
    EXPECT_LT((ekf.nav().p_BinW - shifted).head<2>().norm(), 0.1);
  }
}

TEST(EkfConfig, ParsesTheReplayAndHealthKeys) {
  const auto ok = config::Node::from_string(
      "pose_fusion:\n  max_fix_latency_s: 1.0\n  checkpoint_every_imu: 20\n  coast_after_s: 3\n"
      "  diverged_sigma_m: 5\n  diverged_after_rejects: 4\n  max_fix_extrapolation_s: 0.1\n",
      "t.yaml");
  const EkfConfig c = parse_ekf_config(ok);
  EXPECT_EQ(c.max_fix_latency_s, 1.0);
  EXPECT_EQ(c.checkpoint_every_imu, 20);
  EXPECT_EQ(c.coast_after_s, 3.0);
  EXPECT_EQ(c.diverged_sigma_m, 5.0);
  EXPECT_EQ(c.diverged_after_rejects, 4);
  EXPECT_EQ(c.max_fix_extrapolation_s, 0.1);
  EXPECT_EQ(EkfConfig{}.max_fix_latency_s, 1.5);
  const auto zero = config::Node::from_string("pose_fusion:\n  checkpoint_every_imu: 0\n", "t.yaml");
  EXPECT_THROW(parse_ekf_config(zero), config::ConfigError);
}

}  // namespace
}  // namespace nr5g
