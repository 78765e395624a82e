#include "nr5g/common/stamp_guard.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace nr5g::time {
namespace {

constexpr Ns kMs = 1'000'000;
constexpr Ns kS = kNsPerSec;

StampGuardConfig cfg(Ns lead = 1 * kS, int confirm = 3, std::size_t quorum = 2) {
  StampGuardConfig c;
  c.max_lead_ns = lead;
  c.confirm = confirm;
  c.quorum = quorum;
  return c;
}

TEST(StampGuard, AcceptsAnIncreasingStreamAndCountsIt) {
  StampGuard g(cfg());
  const auto imu = g.stream("imu");
  for (Ns t = 0; t <= 10 * kS; t += 5 * kMs) ASSERT_EQ(g.admit(imu, t), StampVerdict::Accepted) << t;
  EXPECT_EQ(g.count(imu, StampVerdict::Accepted), 2001u);
  EXPECT_EQ(g.last(imu), 10 * kS);
  EXPECT_EQ(g.clock(), 10 * kS);  // the only stream: all there is
}

TEST(StampGuard, RefusesNegativeDuplicateAndOlderStamps) {
  StampGuard g(cfg());
  const auto s = g.stream("imu");
  EXPECT_EQ(g.admit(s, -1), StampVerdict::BeforeStart);
  EXPECT_EQ(g.admit(s, 100 * kMs), StampVerdict::Accepted);
  EXPECT_EQ(g.admit(s, 100 * kMs), StampVerdict::Duplicate);
  EXPECT_EQ(g.admit(s, 99 * kMs), StampVerdict::OutOfOrder);
  EXPECT_EQ(g.admit(s, 105 * kMs), StampVerdict::Accepted);
  EXPECT_EQ(g.count(s, StampVerdict::BeforeStart), 1u);
  EXPECT_EQ(g.count(s, StampVerdict::Duplicate), 1u);
  EXPECT_EQ(g.count(s, StampVerdict::OutOfOrder), 1u);
}

TEST(StampGuard, OneFarFutureSampleIsRefusedAndTheStreamGoesOn) {
  StampGuard g(cfg());
  const auto imu = g.stream("imu");
  const auto odom = g.stream("odom");
  for (Ns t = 0; t < kS; t += 5 * kMs) {
    ASSERT_TRUE(accepted(g.admit(imu, t)));
    if (t % (20 * kMs) == 0) {
      ASSERT_TRUE(accepted(g.admit(odom, t)));
    }
  }
  EXPECT_EQ(g.admit(imu, 1'000'000 * kS), StampVerdict::Future);
  EXPECT_EQ(g.last(imu), kS - 5 * kMs);  // not taken
  for (Ns t = kS; t < 2 * kS; t += 5 * kMs) ASSERT_EQ(g.admit(imu, t), StampVerdict::Accepted) << t;
  EXPECT_EQ(g.count(imu, StampVerdict::Future), 1u);
}

TEST(StampGuard, TheFirstSampleDoesNotSetTheClock) {
  // The clock starts at scenario time 0: a first sample 1e6 s ahead is
  // refused, and the real stream that follows is accepted from its start.
  StampGuard g(cfg());
  const auto prs = g.stream("prs/1");
  EXPECT_EQ(g.admit(prs, 1'000'000 * kS), StampVerdict::Future);
  EXPECT_EQ(g.clock(), 0);
  EXPECT_EQ(g.admit(prs, 40 * kMs), StampVerdict::Accepted);
  EXPECT_EQ(g.clock(), 40 * kMs);
}

TEST(StampGuard, OneStreamAheadDoesNotMoveTheOthersBound) {
  // Quorum 2: one stream a little ahead (within its own lead) does not move
  // the clock, so a fresh stream is still bounded by what two agree on.
  StampGuard g(cfg(1 * kS));
  const auto a = g.stream("a");
  const auto b = g.stream("b");
  const auto c = g.stream("c");
  ASSERT_TRUE(accepted(g.admit(a, 100 * kMs)));
  ASSERT_TRUE(accepted(g.admit(b, 100 * kMs)));
  for (Ns t = 200 * kMs; t <= 1000 * kMs; t += 200 * kMs) ASSERT_TRUE(accepted(g.admit(a, t)));
  EXPECT_EQ(g.clock(), 100 * kMs);                          // b is at 100 ms: that is where two agree
  EXPECT_EQ(g.admit(c, 1500 * kMs), StampVerdict::Future);  // 1.4 s past the clock
  EXPECT_EQ(g.admit(c, 1000 * kMs), StampVerdict::Accepted);
}

TEST(StampGuard, AGenuineJumpOfEveryStreamIsRecoveredAfterConfirmSamples) {
  // A source restarted 300 s later: each stream loses confirm - 1 samples,
  // then follows the new time base.
  StampGuard g(cfg(1 * kS, 3));
  const auto imu = g.stream("imu");
  const auto odom = g.stream("odom");
  for (Ns t = 0; t < kS; t += 20 * kMs) {
    ASSERT_TRUE(accepted(g.admit(imu, t)));
    ASSERT_TRUE(accepted(g.admit(odom, t)));
  }
  const Ns t0 = 300 * kS;
  EXPECT_EQ(g.admit(imu, t0), StampVerdict::Future);
  EXPECT_EQ(g.admit(odom, t0), StampVerdict::Future);
  EXPECT_EQ(g.admit(imu, t0 + 20 * kMs), StampVerdict::Future);
  EXPECT_EQ(g.admit(odom, t0 + 20 * kMs), StampVerdict::Future);
  EXPECT_EQ(g.admit(imu, t0 + 40 * kMs), StampVerdict::Rebased);
  EXPECT_EQ(g.admit(odom, t0 + 40 * kMs), StampVerdict::Rebased);
  EXPECT_EQ(g.admit(imu, t0 + 60 * kMs), StampVerdict::Accepted);
  EXPECT_EQ(g.clock(), t0 + 40 * kMs);
}

TEST(StampGuard, ABurstOfOneStreamAloneNeverRebases) {
  // 64 consistent far-future samples of one stream (one rogue batch), no
  // other stream near them: all refused, the real stream goes on.
  StampGuard g(cfg(1 * kS, 3));
  const auto imu = g.stream("imu");
  const auto odom = g.stream("odom");
  ASSERT_TRUE(accepted(g.admit(imu, 0)));
  ASSERT_TRUE(accepted(g.admit(odom, 0)));
  for (int i = 0; i < 64; ++i) ASSERT_EQ(g.admit(imu, 1'000'000 * kS + i * 5 * kMs), StampVerdict::Future) << i;
  EXPECT_EQ(g.admit(imu, 5 * kMs), StampVerdict::Accepted);
}

TEST(StampGuard, InconsistentFutureSamplesNeverRebaseEvenAlone) {
  // The only stream: consecutive future samples that are not consistent
  // with each other (decreasing, or spread beyond the lead) start new runs.
  StampGuard g(cfg(1 * kS, 3));
  const auto s = g.stream("loc");
  ASSERT_TRUE(accepted(g.admit(s, 0)));
  EXPECT_EQ(g.admit(s, 100 * kS), StampVerdict::Future);
  EXPECT_EQ(g.admit(s, 99 * kS), StampVerdict::Future);   // back: a new run
  EXPECT_EQ(g.admit(s, 200 * kS), StampVerdict::Future);  // too far from the last: a new run
  EXPECT_EQ(g.admit(s, 300 * kS), StampVerdict::Future);
  EXPECT_EQ(g.admit(s, 5 * kMs), StampVerdict::Accepted);
  // A single stream's own consistent run is its only evidence: it re-bases.
  EXPECT_EQ(g.admit(s, 500 * kS), StampVerdict::Future);
  EXPECT_EQ(g.admit(s, 500 * kS + kMs), StampVerdict::Future);
  EXPECT_EQ(g.admit(s, 500 * kS + 2 * kMs), StampVerdict::Rebased);
}

TEST(StampGuard, AnAcceptedSampleEndsARun) {
  StampGuard g(cfg(1 * kS, 3, 1));
  const auto s = g.stream("imu");
  ASSERT_TRUE(accepted(g.admit(s, 0)));
  for (int i = 0; i < 10; ++i) {  // a rogue's future samples interleaved with the real ones
    EXPECT_EQ(g.admit(s, 1000 * kS + i * kMs), StampVerdict::Future) << i;
    EXPECT_EQ(g.admit(s, (i + 1) * 5 * kMs), StampVerdict::Accepted) << i;
  }
}

TEST(StampGuard, ARadioStreamAfterAnOutageFollowsTheClock) {
  // Fixes stop for 10 s while the IMU and odometry go on: the first fix
  // after the outage is bounded by the clock, not by its own old stamp.
  StampGuard g(cfg(1 * kS));
  const auto imu = g.stream("imu");
  const auto odom = g.stream("odom");
  const auto fix = g.stream("fix");
  ASSERT_TRUE(accepted(g.admit(fix, 0)));
  for (Ns t = 0; t <= 12 * kS; t += 20 * kMs) {
    ASSERT_TRUE(accepted(g.admit(imu, t)));
    ASSERT_TRUE(accepted(g.admit(odom, t)));
  }
  EXPECT_EQ(g.admit(fix, 12 * kS), StampVerdict::Accepted);
}

TEST(StampGuard, BadConfigurationIsRefused) {
  EXPECT_THROW(StampGuard(cfg(0)), std::invalid_argument);
  EXPECT_THROW(StampGuard(cfg(kS, 1)), std::invalid_argument);
  EXPECT_THROW(StampGuard(cfg(kS, 3, 0)), std::invalid_argument);
}

TEST(StampGuard, ReasonNames) {
  EXPECT_STREQ(to_string(StampVerdict::Future), "stamp_future");
  EXPECT_STREQ(to_string(StampVerdict::OutOfOrder), "stamp_out_of_order");
  EXPECT_STREQ(to_string(StampVerdict::Duplicate), "stamp_duplicate");
  EXPECT_STREQ(to_string(StampVerdict::BeforeStart), "stamp_before_start");
  EXPECT_STREQ(to_string(StampVerdict::Rebased), "stamp_rebased");
}

}  // namespace
}  // namespace nr5g::time
