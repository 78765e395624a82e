// ProgressGate: the lockstep rule (a sample at t goes out only when every
// paced process has got to t - lead), idle detection, start-up.
#include <gtest/gtest.h>

#include "nr5g/common/progress_gate.hpp"

namespace {

using nr5g::time::from_sec;
using nr5g::time::Ns;
using nr5g::time::ProgressGate;

constexpr Ns kLead = 200'000'000;     // 0.2 s
constexpr Ns kStall = 1'000'000'000;  // 1 s of wall time

TEST(ProgressGate, EmptyListIsAlwaysOpen) {
  ProgressGate g({}, kLead, kStall);
  EXPECT_FALSE(g.enabled());
  EXPECT_TRUE(g.all_reported());
  EXPECT_TRUE(g.open(from_sec(1e6), 0));
}

TEST(ProgressGate, OpensOnlyWithinTheLeadOfTheSlowest) {
  ProgressGate g({"a", "b"}, kLead, kStall);
  EXPECT_FALSE(g.all_reported());
  EXPECT_EQ(g.missing(), "a,b");
  g.report("a", from_sec(1.0), 0);
  g.report("b", from_sec(0.5), 0);
  EXPECT_TRUE(g.all_reported());
  EXPECT_TRUE(g.open(from_sec(0.7), 10));    // 0.7 - 0.2 = 0.5: b is there
  EXPECT_FALSE(g.open(from_sec(0.71), 10));  // b is 0.01 s short
  EXPECT_EQ(g.holder(from_sec(0.71)), "b");
  g.report("b", from_sec(0.6), 20);
  EXPECT_TRUE(g.open(from_sec(0.71), 20));
  EXPECT_EQ(g.holder(from_sec(0.71)), "");
  EXPECT_EQ(g.slowest(), from_sec(0.6));
  EXPECT_EQ(g.stalls(), 0u);
}

TEST(ProgressGate, IgnoresProcessesNotListed) {
  ProgressGate g({"a"}, kLead, kStall);
  EXPECT_FALSE(g.report("stranger", from_sec(-5.0), 0));
  EXPECT_TRUE(g.report("a", from_sec(1.0), 0));
  EXPECT_TRUE(g.open(from_sec(1.2), 0));
}

TEST(ProgressGate, NotYetReportedHoldsOnlyBeyondTheLead) {
  // Before its first report a process counts as at -1 ns: the first lead of
  // the scenario may go out, nothing beyond (it could not take it in yet).
  ProgressGate g({"a"}, kLead, kStall);
  EXPECT_TRUE(g.open(from_sec(0.1), 0));
  EXPECT_FALSE(g.open(from_sec(0.3), 0));
}

TEST(ProgressGate, ASilentProcessIsTakenAsGoneUntilItReportsAgain) {
  ProgressGate g({"rx", "pf"}, kLead, kStall);
  const Ns t0 = 0;
  g.report("rx", from_sec(2.0), t0);
  g.report("pf", from_sec(2.9), t0);
  // rx holds at 3.0 but has not been heard for only 0.5 s of wall time: wait.
  EXPECT_FALSE(g.open(from_sec(3.0), t0 + from_sec(0.5)));
  // After 1 s without a report it is gone (killed, stopped).
  EXPECT_TRUE(g.open(from_sec(3.0), t0 + from_sec(1.5)));
  EXPECT_EQ(g.stalls(), 1u);
  EXPECT_EQ(g.stall_summary(), "rx=1");
  g.report("pf", from_sec(2.95), t0 + from_sec(1.5));       // pf moves on
  EXPECT_TRUE(g.open(from_sec(3.1), t0 + from_sec(1.6)));   // pf paces: 3.1 - 0.2 <= 2.95
  EXPECT_FALSE(g.open(from_sec(3.2), t0 + from_sec(1.6)));  // pf holds (it moved 0.1 s ago)
  // rx reports again (input is back): it is waited for once more.
  g.report("rx", from_sec(2.5), t0 + from_sec(2.0));
  g.report("pf", from_sec(4.0), t0 + from_sec(2.0));
  EXPECT_FALSE(g.open(from_sec(3.0), t0 + from_sec(2.1)));
  EXPECT_EQ(g.holder(from_sec(3.0)), "rx");
  g.report("rx", from_sec(2.8), t0 + from_sec(2.2));
  EXPECT_TRUE(g.open(from_sec(3.0), t0 + from_sec(2.2)));
}

TEST(ProgressGate, ARestartedProcessIsPacedAgainOnceItHasCaughtUp) {
  ProgressGate g({"fg", "rx"}, kLead, kStall);
  g.report("fg", from_sec(10.0), 0);
  g.report("rx", from_sec(10.0), 0);
  EXPECT_TRUE(g.open(from_sec(10.2), 0));
  // fg restarts: ready again (-1). It missed the data since, and the source
  // must not wait for it (it would wait for nothing: fg has no input).
  g.report("fg", -1, from_sec(0.1));
  EXPECT_EQ(g.rejoins(), 1u);
  EXPECT_TRUE(g.open(from_sec(10.2), from_sec(0.2)));
  g.report("rx", from_sec(11.0), from_sec(0.5));
  EXPECT_TRUE(g.open(from_sec(11.2), from_sec(0.5)));
  // It takes in live data: 11.1 is within the lead of 11.2, so it is paced again.
  g.report("fg", from_sec(11.1), from_sec(0.6));
  g.report("rx", from_sec(11.3), from_sec(0.6));
  EXPECT_TRUE(g.open(from_sec(11.2), from_sec(0.6)));
  EXPECT_FALSE(g.open(from_sec(11.4), from_sec(0.7)));
  EXPECT_EQ(g.holder(from_sec(11.4)), "fg");
  EXPECT_EQ(g.stalls(), 0u);
}

TEST(ProgressGate, AProcessThatIsHeardIsWaitedForEvenIfItDoesNotMove) {
  // Busy or starved of CPU: its heartbeat repeats the same stamp.
  ProgressGate g({"busy", "b"}, kLead, kStall);
  Ns wall = 0;
  for (int i = 0; i < 100; ++i, wall += from_sec(0.5)) {  // 50 s
    g.report("busy", from_sec(1.0), wall);
    g.report("b", from_sec(5.0), wall);
    EXPECT_FALSE(g.open(from_sec(1.5), wall + from_sec(0.4)));
  }
  EXPECT_EQ(g.stalls(), 0u);
  EXPECT_EQ(g.holder(from_sec(1.5)), "busy");
  EXPECT_EQ(g.unmoved_for("busy", wall), wall);
  EXPECT_EQ(g.unmoved_for("b", wall), wall);
  EXPECT_EQ(g.unmoved_for("nobody", wall), 0);
  EXPECT_EQ(g.progress_summary(), "b=5.000 busy=1.000");
}

TEST(ProgressGate, AMovingProcessIsNeverTakenAsIdle) {
  // A slow process that keeps moving holds the gate however long it takes.
  ProgressGate g({"slow"}, kLead, kStall);
  Ns wall = 0;
  for (int i = 0; i < 100; ++i) {
    g.report("slow", from_sec(0.01 * i), wall);
    wall += from_sec(0.5);  // 0.5 s of wall time per 10 ms of scenario time
    EXPECT_FALSE(g.open(from_sec(0.01 * i + 0.3), wall));
  }
  EXPECT_EQ(g.stalls(), 0u);
}

TEST(ProgressGate, RejectsNonsenseSettings) {
  EXPECT_THROW(ProgressGate({"a"}, 0, kStall), std::invalid_argument);
  EXPECT_THROW(ProgressGate({"a"}, kLead, 0), std::invalid_argument);
  EXPECT_THROW(ProgressGate({""}, kLead, kStall), std::invalid_argument);
}

}  // namespace

// HoldQueue: the clock stream held until the upstream producer got there.
#include <string>

#include "nr5g/common/hold_queue.hpp"

namespace {

using nr5g::time::HoldQueue;

TEST(HoldQueue, ReleasesUpToTheWatermarkInArrivalOrder) {
  HoldQueue<int> q(from_sec(0.5));
  std::vector<int> out;
  auto take = [&](int v) { out.push_back(v); };
  for (int i = 1; i <= 10; ++i) q.push(from_sec(0.01 * i), i);
  q.release(take);
  EXPECT_TRUE(out.empty());  // no watermark yet, 0.09 s < horizon
  q.set_watermark(from_sec(0.045));
  q.release(take);
  EXPECT_EQ(out, (std::vector<int>{1, 2, 3, 4}));
  q.set_watermark(from_sec(0.02));  // never goes back
  EXPECT_EQ(q.watermark(), from_sec(0.045));
  q.set_watermark(from_sec(0.1));
  q.release(take);
  EXPECT_EQ(out.size(), 10u);
  EXPECT_EQ(q.released_by_horizon(), 0u);
}

TEST(HoldQueue, AQuietProducerHoldsAtMostTheHorizon) {
  HoldQueue<int> q(from_sec(0.5));
  std::vector<int> out;
  auto take = [&](int v) { out.push_back(v); };
  q.set_watermark(from_sec(0.0));
  for (int i = 1; i <= 100; ++i) {  // 1 s of 100 Hz samples, producer silent
    q.push(from_sec(0.01 * i), i);
    q.release(take);
  }
  // Everything older than newest - 0.5 s went out: samples 1..50.
  ASSERT_EQ(out.size(), 50u);
  EXPECT_EQ(out.back(), 50);
  EXPECT_EQ(q.released_by_horizon(), 50u);
  EXPECT_EQ(q.size(), 50u);
  q.drain(take);
  EXPECT_EQ(out.size(), 100u);
}

TEST(HoldQueue, ReleasedThroughIsJustBeforeTheOldestHeldSample) {
  HoldQueue<int> q(from_sec(0.5));
  auto ignore = [](int) {};
  EXPECT_EQ(q.released_through(), INT64_MIN);
  EXPECT_EQ(q.released_through(from_sec(0.3)), from_sec(0.3));  // nothing pushed: the producer's word
  for (int i = 1; i <= 4; ++i) q.push(from_sec(0.1 * i), i);
  q.set_watermark(from_sec(0.25));
  q.release(ignore);
  EXPECT_EQ(q.released_through(), from_sec(0.3) - 1);  // 0.3 s is held
  EXPECT_EQ(q.last_released(), from_sec(0.2));         // what has really gone out
  EXPECT_EQ(q.released_through(from_sec(1.0)), from_sec(0.3) - 1) << "held samples win over the producer";
  q.set_watermark(from_sec(0.4));
  q.release(ignore);
  EXPECT_EQ(q.released_through(), from_sec(0.4));
  EXPECT_EQ(q.released_through(from_sec(0.7)), from_sec(0.7)) << "nothing held: up to the producer's progress";
  EXPECT_EQ(q.released_through(from_sec(0.2)), from_sec(0.4));
}

TEST(HoldQueue, AProducerNotHeardOpensTheQueueAfterTheStallUntilItIsHeardAgain) {
  HoldQueue<int> q(from_sec(0.5));
  q.set_stall(from_sec(3.0));
  std::vector<int> out;
  auto take = [&](int v) { out.push_back(v); };
  q.set_watermark(from_sec(0.0));
  q.heard(from_sec(90.0));
  EXPECT_FALSE(q.tick(from_sec(100.0)));  // nothing held: no stall
  q.push(from_sec(0.1), 1);
  q.push(from_sec(0.2), 2);
  q.heard(from_sec(101.0));
  EXPECT_FALSE(q.tick(from_sec(103.0)));
  EXPECT_FALSE(q.tick(from_sec(104.0)));  // 3 s since it was heard: not yet
  q.release(take);
  EXPECT_TRUE(out.empty());
  EXPECT_TRUE(q.tick(from_sec(104.5)));
  EXPECT_FALSE(q.tick(from_sec(105.0))) << "opens once per stall";
  EXPECT_TRUE(q.open());
  q.release(take);
  EXPECT_EQ(out, (std::vector<int>{1, 2}));
  q.push(from_sec(0.3), 3);  // open: goes at once
  q.release(take);
  EXPECT_EQ(out.size(), 3u);
  EXPECT_EQ(q.released_by_stall(), 3u);
  EXPECT_EQ(q.released_by_horizon(), 0u);
  q.heard(from_sec(106.0));  // the producer is back: held again
  EXPECT_FALSE(q.open());
  q.push(from_sec(0.4), 4);
  q.release(take);
  EXPECT_EQ(out.size(), 3u);
  EXPECT_FALSE(q.tick(from_sec(107.0)));
  EXPECT_EQ(q.stalls(), 1u);
}

TEST(HoldQueue, AProducerThatIsHeardIsWaitedForHoweverLongItDoesNotMove) {
  // Busy or starved of CPU: its heartbeat comes, its progress does not.
  HoldQueue<int> q(from_sec(0.5));
  q.set_stall(from_sec(3.0));
  q.set_watermark(from_sec(1.0));
  q.push(from_sec(1.1), 1);
  std::vector<int> out;
  for (int i = 0; i < 200; ++i) {  // 100 s of wall time
    q.heard(from_sec(0.5 * i));
    EXPECT_FALSE(q.tick(from_sec(0.5 * i + 0.25)));
    q.release([&](int v) { out.push_back(v); });
  }
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(q.stalls(), 0u);
}

TEST(HoldQueue, ARestartedProducerIsNotWaitedForUntilItHasCaughtUp) {
  // rem_mapper and factor_graph wait for each other: a restarted one starts
  // from nothing, and waiting for it would wait for ever.
  HoldQueue<int> q(from_sec(0.5));
  q.set_stall(from_sec(3.0));
  std::vector<int> out;
  auto take = [&](int v) { out.push_back(v); };
  q.set_watermark(from_sec(1.0));
  q.push(from_sec(0.9), 1);
  q.push(from_sec(1.1), 2);
  q.release(take);
  EXPECT_EQ(out, (std::vector<int>{1}));
  q.rejoin();
  q.heard(from_sec(10.0));  // heard, but restarted: still open
  EXPECT_TRUE(q.open());
  q.release(take);
  EXPECT_EQ(out, (std::vector<int>{1, 2}));
  q.set_watermark(-1);  // its "ready"
  q.push(from_sec(1.2), 3);
  q.release(take);
  EXPECT_EQ(out.size(), 3u) << "not caught up yet: goes at once";
  q.set_watermark(from_sec(1.2));  // it has got to what went through: held again
  EXPECT_FALSE(q.open());
  q.push(from_sec(1.3), 4);
  q.release(take);
  EXPECT_EQ(out.size(), 3u);
  q.set_watermark(from_sec(1.3));
  q.release(take);
  EXPECT_EQ(out, (std::vector<int>{1, 2, 3, 4}));
}

TEST(HoldQueue, AProducerNeverHeardStartsTheClockAtTheFirstHeldSample) {
  HoldQueue<int> q(from_sec(0.5));
  q.set_stall(from_sec(3.0));
  q.push(from_sec(0.1), 1);
  EXPECT_FALSE(q.tick(from_sec(50.0)));
  EXPECT_FALSE(q.tick(from_sec(53.0)));
  EXPECT_TRUE(q.tick(from_sec(53.5)));
}

TEST(HoldQueue, TwoStreamsComeOutInStampOrderWhateverTheirArrival) {
  // IMU (rank 0) at 100 Hz and odometry (rank 1) at 50 Hz, the odometry
  // batch arriving after the IMU batch that covers it, or before.
  for (bool odom_first : {false, true}) {
    HoldQueue<std::string> q(from_sec(0.5));
    std::vector<std::string> out;
    auto imu = [&] {
      for (int i = 1; i <= 4; ++i) q.push(from_sec(0.01 * i), "i" + std::to_string(i), 0);
    };
    auto odom = [&] {
      for (int i = 1; i <= 2; ++i) q.push(from_sec(0.02 * i), "o" + std::to_string(2 * i), 1);
    };
    if (odom_first) {
      odom();
      imu();
    } else {
      imu();
      odom();
    }
    q.set_watermark(from_sec(1.0));
    q.release([&](const std::string& v) { out.push_back(v); });
    EXPECT_EQ(out, (std::vector<std::string>{"i1", "i2", "o2", "i3", "i4", "o4"})) << "odometry first: " << odom_first;
  }
}

// The start gate: how many listed processes read a topic, from the inputs
// their latest report announced (unlisted processes do not count).
TEST(ProgressGate, CountsTheReadersTheListedProcessesAnnounce) {
  ProgressGate g({"pose_fusion", "factor_graph", "rem_mapper"}, from_sec(0.2), from_sec(3.0));
  EXPECT_EQ(g.readers_of("nr5g/imu"), 0u);
  g.report("pose_fusion", -1, 0, {"nr5g/imu", "nr5g/wheel_odom", "nr5g/ue_fix"});
  g.report("factor_graph", -1, 0, {"nr5g/imu", "nr5g/wheel_odom"});
  g.report("evaluator", -1, 0, {"nr5g/imu"});  // not listed
  EXPECT_EQ(g.readers_of("nr5g/imu"), 2u);
  EXPECT_EQ(g.readers_of("nr5g/ue_fix"), 1u);
  EXPECT_EQ(g.readers_of("nr5g/ground_truth"), 0u);
  g.report("rem_mapper", -1, 0, {"nr5g/imu"});
  EXPECT_EQ(g.readers_of("nr5g/imu"), 3u);
  g.report("rem_mapper", from_sec(1.0), 0);  // a report without inputs keeps the announced ones
  EXPECT_EQ(g.readers_of("nr5g/imu"), 3u);
}

TEST(HoldQueue, DisabledReleasesAtOnce) {
  HoldQueue<int> q(0);
  std::vector<int> out;
  q.push(from_sec(5.0), 1);
  q.release([&](int v) { out.push_back(v); });
  EXPECT_EQ(out, (std::vector<int>{1}));
  EXPECT_FALSE(q.enabled());
}

}  // namespace

namespace {

TEST(ProgressGate, NamesTheReadersThatHaveNotMatchedAWriterYet) {
  ProgressGate g({"a", "b"}, kLead, kStall);
  g.report("a", -1, 0, {"nr5g/imu", "nr5g/prs"}, {0, 1});
  g.report("b", -1, 0, {"nr5g/imu"}, {1});
  EXPECT_EQ(g.readers_of("nr5g/imu"), 2u);
  EXPECT_EQ(g.not_matching("nr5g/imu"), "a");
  EXPECT_EQ(g.not_matching("nr5g/prs"), "");
  g.report("a", -1, 1, {"nr5g/imu", "nr5g/prs"}, {1, 1});  // its ready heartbeat: matched now
  EXPECT_EQ(g.not_matching("nr5g/imu"), "");
  g.report("a", from_sec(1.0), 2);  // later reports list no inputs: the last ones stay
  EXPECT_EQ(g.not_matching("nr5g/imu"), "");
  EXPECT_EQ(g.readers_of("nr5g/imu"), 2u);
}

}  // namespace
