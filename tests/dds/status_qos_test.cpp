// nr5g/status reports a process's endpoints; QoS mismatches are counted.
#include <atomic>
#include <mutex>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "nr5g/dds/participant.hpp"
#include "nr5g/dds/status.hpp"
#include "process.hpp"

namespace {

nr5g::dds::Options domain(int d) {
  nr5g::dds::Options o;
  o.domain = d;
  return o;
}

}  // namespace

TEST(Status, RobotSimReportsItsTopicsRatesAndMatches) {
  const int d = 124;
  nr5g::dds::Participant participant("status_probe", domain(d));
  std::mutex m;
  std::vector<nr5g::msg::ProcessStatus> seen;
  auto reader = participant.reader<nr5g::msg::ProcessStatus>(
      nr5g::dds::topic::kStatus, [&](const nr5g::msg::ProcessStatus& s, const nr5g::dds::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(m);
        seen.push_back(s);
      });
  auto imu = participant.reader<nr5g::msg::ImuBatch>(nr5g::dds::topic::kImu,
                                                     [](const nr5g::msg::ImuBatch&, const nr5g::dds::ReceiveInfo&) {});
  nr5g::test::Process sim({nr5g::test::bin("robot_sim"), "--scenario", "smoke", "--rate", "1", "--wait", "nr5g/imu:1",
                           "--domain", std::to_string(d)});
  // A status sample from the running robot_sim whose IMU writer has published at ~200 Hz.
  const bool ok = nr5g::test::eventually(
      [&] {
        std::lock_guard<std::mutex> lock(m);
        for (const auto& s : seen) {
          if (s.process() != "robot_sim" || s.state() != "running") continue;
          for (const auto& t : s.topics())
            if (t.topic() == "nr5g/imu" && t.is_writer() && t.matched() >= 1 && t.samples() > 100 &&
                t.rate_hz() > 150.0 && t.rate_hz() < 250.0)
              return true;
        }
        return false;
      },
      std::chrono::seconds(15));
  sim.signal(SIGINT);
  EXPECT_EQ(sim.wait(std::chrono::seconds(20)), 0) << sim.output();
  EXPECT_TRUE(ok) << "no running robot_sim status with an IMU writer near 200 Hz; output:\n" << sim.output();
  std::lock_guard<std::mutex> lock(m);
  ASSERT_FALSE(seen.empty());
  if (!ok)
    for (const auto& s : seen) {
      std::printf("status %s state=%s topics=%zu\n", s.process().c_str(), s.state().c_str(), s.topics().size());
      for (const auto& t : s.topics())
        std::printf("  %s writer=%d matched=%d samples=%llu rate=%.1f\n", t.topic().c_str(), t.is_writer(), t.matched(),
                    static_cast<unsigned long long>(t.samples()), t.rate_hz());
    }
  EXPECT_EQ(seen.front().process_key(), nr5g::dds::process_key("robot_sim"));
}

TEST(QosMismatch, IsCountedOnBothSides) {
  const int d = 125;
  nr5g::dds::Participant a("mismatch_writer", domain(d));
  nr5g::dds::Participant b("mismatch_reader", domain(d));
  auto writer = a.writer<nr5g::msg::ImuBatch>(nr5g::dds::topic::kImu);  // volatile
  // A reader asking for transient-local durability on the same topic cannot match.
  const nr5g::dds::TopicSpec greedy{nr5g::dds::topic::kImu.name, "latched"};
  auto reader = b.reader<nr5g::msg::ImuBatch>(greedy, [](const nr5g::msg::ImuBatch&, const nr5g::dds::ReceiveInfo&) {});
  EXPECT_TRUE(
      nr5g::test::eventually([&] { return writer->counters().incompatible_qos.load() > 0; }, std::chrono::seconds(10)));
  EXPECT_TRUE(
      nr5g::test::eventually([&] { return reader->counters().incompatible_qos.load() > 0; }, std::chrono::seconds(10)));
  EXPECT_EQ(writer->matched(), 0);
  EXPECT_EQ(reader->matched(), 0);
}

TEST(LateJoiner, TransientLocalStatusReachesALateReader) {
  const int d = 126;
  nr5g::dds::Participant a("early", domain(d));
  nr5g::dds::StatusPublisher status(a, 0.2);
  status.set_state("running", "published before the reader existed");
  status.publish_now();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  nr5g::dds::Participant b("late", domain(d));
  std::atomic<bool> got{false};
  auto reader = b.reader<nr5g::msg::ProcessStatus>(
      nr5g::dds::topic::kStatus, [&](const nr5g::msg::ProcessStatus& s, const nr5g::dds::ReceiveInfo&) {
        if (s.process() == "early") got = true;
      });
  EXPECT_TRUE(nr5g::test::eventually([&] { return got.load(); }, std::chrono::seconds(10)));
}

// A stream reader that matched its writer late counts what it missed (the
// header.seq of the writer's first message it received); a latched topic's
// late joiner, which is meant to take only the last state, does not.
TEST(LateJoiner, AStreamReaderCountsTheMessagesItMissed) {
  const int d = 145;
  nr5g::dds::Participant a("early_writer", domain(d));
  nr5g::dds::Participant b("late_reader", domain(d));
  auto writer = a.writer<nr5g::msg::ImuBatch>(nr5g::dds::topic::kImu);
  auto cells = a.writer<nr5g::msg::CellInfo>(nr5g::dds::topic::kCellInfo);
  nr5g::msg::ImuBatch m;
  nr5g::msg::CellInfo c;
  for (int i = 0; i < 5; ++i) {  // nobody reads yet
    m.header().stamp_ns(i);
    writer->write(m);
    c.gnb_id(static_cast<uint32_t>(i));
    cells->write(c);
  }
  std::atomic<int> got{0}, got_cells{0};
  auto reader = b.reader<nr5g::msg::ImuBatch>(
      nr5g::dds::topic::kImu, [&](const nr5g::msg::ImuBatch&, const nr5g::dds::ReceiveInfo&) { ++got; });
  auto cell_r = b.reader<nr5g::msg::CellInfo>(
      nr5g::dds::topic::kCellInfo, [&](const nr5g::msg::CellInfo&, const nr5g::dds::ReceiveInfo&) { ++got_cells; });
  ASSERT_TRUE(nr5g::test::eventually([&] { return writer->matched() >= 1 && cells->matched() >= 1; },
                                     std::chrono::seconds(10)));
  for (int i = 5; i < 8; ++i) {
    m.header().stamp_ns(i);
    writer->write(m);
  }
  ASSERT_TRUE(
      nr5g::test::eventually([&] { return got.load() == 3 && got_cells.load() == 5; }, std::chrono::seconds(10)));
  EXPECT_EQ(reader->counters().joined_late.load(), 5u) << "messages 0..4 went out before the match";
  EXPECT_EQ(reader->counters().lost.load(), 0u);
  EXPECT_EQ(cell_r->counters().joined_late.load(), 0u) << "latched state: the late joiner is served";
}

TEST(ReaderCallback, AnExceptionIsCountedAsRejectedNotACrash) {
  const int d = 128;
  nr5g::dds::Participant a("thrower_writer", domain(d));
  nr5g::dds::Participant b("thrower_reader", domain(d));
  auto writer = a.writer<nr5g::msg::ImuBatch>(nr5g::dds::topic::kImu);
  std::atomic<int> calls{0};
  auto reader = b.reader<nr5g::msg::ImuBatch>(nr5g::dds::topic::kImu,
                                              [&](const nr5g::msg::ImuBatch&, const nr5g::dds::ReceiveInfo&) {
                                                ++calls;
                                                throw std::runtime_error("bad sample");
                                              });
  ASSERT_TRUE(nr5g::test::eventually([&] { return writer->matched() >= 1 && reader->matched() >= 1; },
                                     std::chrono::seconds(10)));
  nr5g::msg::ImuBatch m;
  for (int i = 0; i < 3; ++i) {
    m.header().stamp_ns(i);
    writer->write(m);
  }
  EXPECT_TRUE(
      nr5g::test::eventually([&] { return reader->counters().rejected.load() == 3; }, std::chrono::seconds(10)));
  EXPECT_EQ(calls.load(), 3);
}

// Batched topics: the writer numbers samples and messages, sends a full batch
// by itself, and a throwing per-sample handler costs only that sample.
TEST(BatchTopics, SamplesArriveInOrderAndAThrowingSampleCostsOnlyItself) {
  const int d = 129;
  nr5g::dds::Participant a("batch_writer", domain(d));
  nr5g::dds::Participant b("batch_reader", domain(d));
  auto writer = a.batch_writer<nr5g::msg::ImuBatch>(nr5g::dds::topic::kImu);
  std::vector<std::pair<uint32_t, int64_t>> got;  // (sample seq, stamp)
  std::vector<uint32_t> message_seqs;
  std::vector<std::size_t> batch_ends;
  auto raw = b.reader<nr5g::msg::ImuBatch>(
      nr5g::dds::topic::kImu, [&](const nr5g::msg::ImuBatch& m, const nr5g::dds::ReceiveInfo&) {
        message_seqs.push_back(m.header().seq());  // callbacks of one participant are serialised
      });
  auto reader = b.batch_reader<nr5g::msg::ImuBatch>(
      nr5g::dds::topic::kImu,
      [&](const nr5g::msg::Imu& s, const nr5g::dds::ReceiveInfo&) {
        if (s.header().stamp_ns() == 7) throw std::runtime_error("bad sample");
        got.emplace_back(s.header().seq(), s.header().stamp_ns());
      },
      [&] { batch_ends.push_back(got.size()); });
  ASSERT_TRUE(nr5g::test::eventually([&] { return writer->matched() >= 2; }, std::chrono::seconds(10)));
  nr5g::msg::Imu s;
  s.robot_id(3);
  const int n = static_cast<int>(nr5g::msg::MAX_BATCH) + 10;  // one full batch goes out by itself
  for (int i = 0; i < n; ++i) {
    s.header().stamp_ns(i);
    ASSERT_TRUE(writer->add(s));
    if (i == 4) {
      ASSERT_TRUE(writer->publish());  // a burst of 5
    }
  }
  EXPECT_EQ(writer->pending(), static_cast<std::size_t>(n - 5 - static_cast<int>(nr5g::msg::MAX_BATCH)));
  ASSERT_TRUE(writer->publish());
  EXPECT_TRUE(
      nr5g::test::eventually([&] { return reader->counters().rejected.load() == 1; }, std::chrono::seconds(10)));
  EXPECT_TRUE(nr5g::test::eventually(
      [&] {
        std::lock_guard<std::mutex> lock(b.callback_mutex());
        return got.size() == static_cast<std::size_t>(n - 1);
      },
      std::chrono::seconds(10)));
  std::lock_guard<std::mutex> lock(b.callback_mutex());
  for (std::size_t i = 0; i < got.size(); ++i) {
    const int64_t stamp = static_cast<int64_t>(i < 7 ? i : i + 1);  // 7 was rejected
    EXPECT_EQ(got[i].second, stamp);
    EXPECT_EQ(got[i].first, static_cast<uint32_t>(stamp));
  }
  // Three messages: the burst of 5, the full batch, the rest; numbered 0, 1, 2.
  EXPECT_EQ(batch_ends, (std::vector<std::size_t>{5, 5 + nr5g::msg::MAX_BATCH - 1, static_cast<std::size_t>(n - 1)}));
  EXPECT_EQ(message_seqs, (std::vector<uint32_t>{0, 1, 2}));
}

// Exact watermarks: a consumer applies a producer's progress only once it
// has the outputs that progress covers (Progress.written), and hears the
// producer's heartbeat while its progress does not move.
TEST(Progress, AReportIsAppliedOnlyOnceTheOutputsItCoversHaveArrived) {
  const int d = 147;
  nr5g::dds::Participant producer("producer", domain(d));
  nr5g::dds::Participant consumer("consumer", domain(d));
  auto out = producer.writer<nr5g::msg::ImuBatch>(nr5g::dds::topic::kImu);
  nr5g::dds::StatusPublisher status(producer, 1.0, 0.0);
  nr5g::msg::ImuBatch m;
  for (int i = 0; i < 5; ++i) out->write(m);  // before the consumer reads: it never gets these
  std::atomic<int> got{0}, heard{0};
  std::atomic<int64_t> applied{INT64_MIN};
  auto data = consumer.reader<nr5g::msg::ImuBatch>(
      nr5g::dds::topic::kImu, [&](const nr5g::msg::ImuBatch&, const nr5g::dds::ReceiveInfo&) { ++got; });
  auto progress = nr5g::dds::progress_reader(
      consumer, "producer", [&](nr5g::time::Ns t) { applied = t; }, [&] { ++heard; });
  ASSERT_TRUE(nr5g::test::eventually([&] { return out->matched() >= 1; }, std::chrono::seconds(10)));
  status.set_scenario_time(42);  // "I have written 5 messages by t = 42"
  // Heard (the report and its heartbeats every 0.5 s) but not applied: the
  // consumer has none of the 5 messages the report covers.
  ASSERT_TRUE(nr5g::test::eventually([&] { return heard.load() >= 3; }, std::chrono::seconds(10)));
  EXPECT_EQ(applied.load(), INT64_MIN) << "applied before the data it covers";
  out->write(m);  // message 5: the consumer now has everything up to it
  ASSERT_TRUE(nr5g::test::eventually([&] { return applied.load() == 42; }, std::chrono::seconds(10)));
  EXPECT_EQ(got.load(), 1);
}
