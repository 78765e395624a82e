#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "nr5g/evaluator/stream_stats.hpp"

using nr5g::eval::StreamStats;

TEST(StreamStats, SeqGapsCountLostSamples) {
  StreamStats s;
  for (uint64_t seq : {0, 1, 2, 5, 6, 10}) s.add(seq, static_cast<nr5g::time::Ns>(seq) * 5'000'000, 0, 0);
  EXPECT_EQ(s.samples(), 6u);
  EXPECT_EQ(s.seq_gaps(), 2u + 3u);
  EXPECT_EQ(s.seq_out_of_order(), 0u);
  EXPECT_EQ(s.stamp_out_of_order(), 0u);
  // 6 samples over 50 ms of scenario time.
  EXPECT_NEAR(s.rate_hz(), 5.0 / 0.05, 1e-9);
}

TEST(StreamStats, LateSampleIsOutOfOrderNotAGap) {
  StreamStats s;
  s.add(0, 0, 0, 0);
  s.add(2, 10, 0, 0);  // 1 is missing ...
  s.add(1, 5, 0, 0);   // ... and arrives late
  s.add(3, 15, 0, 0);
  EXPECT_EQ(s.seq_gaps(), 1u);
  EXPECT_EQ(s.seq_out_of_order(), 1u);
  EXPECT_EQ(s.stamp_out_of_order(), 1u);
  EXPECT_EQ(s.first_stamp_ns(), 0);
}

TEST(StreamStats, LatencyPercentilesNearestRank) {
  StreamStats s(true);
  // Latencies 1..100 ms.
  for (int i = 1; i <= 100; ++i) s.add(static_cast<uint64_t>(i), i, 1'000'000'000, 1'000'000'000 + i * 1'000'000);
  const auto l = s.latency();
  EXPECT_EQ(l.samples, 100u);
  EXPECT_NEAR(l.p50_ms, 50.0, 1e-4);
  EXPECT_NEAR(l.p99_ms, 99.0, 1e-4);
  EXPECT_NEAR(l.max_ms, 100.0, 1e-4);
  EXPECT_NEAR(l.mean_ms, 50.5, 1e-4);
}

TEST(StreamStats, JsonListsEveryTopic) {
  std::map<std::string, StreamStats> m;
  m.emplace("nr5g/imu", StreamStats(false, ""));
  m.emplace("nr5g/localization", StreamStats(true, "localization.tum"));
  m.at("nr5g/imu").add(0, 0, 0, 0);
  m.at("nr5g/imu").add(2, 10'000'000, 0, 0);
  m.at("nr5g/localization").add(0, 0, 0, 2'000'000);
  const auto j = nlohmann::json::parse(nr5g::eval::streams_json(m, {"smoke", "default", 1.5, {}, {}, {}}));
  EXPECT_EQ(j["topics"]["nr5g/imu"]["seq_gaps"], 1);
  EXPECT_TRUE(j["topics"]["nr5g/imu"]["recorded_as"].is_null());
  EXPECT_FALSE(j["topics"]["nr5g/imu"].contains("latency_ms"));
  EXPECT_NEAR(j["topics"]["nr5g/localization"]["latency_ms"]["p50"].get<double>(), 2.0, 1e-6);
  EXPECT_EQ(j["topics"]["nr5g/localization"]["recorded_as"], "localization.tum");
  EXPECT_EQ(j["scenario"], "smoke");
}

TEST(StreamStats, PoseFlagsAreCountedPerNamedBit) {
  std::map<std::string, StreamStats> m;
  m.emplace("nr5g/localization", StreamStats(true, "localization.tum", true));
  m.emplace("nr5g/imu", StreamStats(false, ""));
  auto& loc = m.at("nr5g/localization");
  const uint32_t flags[] = {0, 1, 1, 2, 3, 0, 8};  // no_radio x3, initialising x2, an unnamed bit 3 once
  uint64_t seq = 0;
  for (uint32_t f : flags) {
    loc.add(seq, static_cast<nr5g::time::Ns>(seq) * 5'000'000, 0, 0);
    loc.add_flags(f);
    ++seq;
  }
  EXPECT_EQ(loc.flagged(), 5u);
  EXPECT_EQ(loc.flag_count(0), 3u);
  EXPECT_EQ(loc.flag_count(1), 2u);
  const auto j = nlohmann::json::parse(nr5g::eval::streams_json(m, {"smoke", "default", 1.0, {}, {}, {}}));
  const auto& f = j["topics"]["nr5g/localization"]["flags"];
  EXPECT_EQ(f["any"], 5);
  EXPECT_EQ(f["no_radio"], 3);
  EXPECT_EQ(f["initialising"], 2);
  EXPECT_EQ(f["bit3"], 1);
  EXPECT_FALSE(j["topics"]["nr5g/imu"].contains("flags"));
}

// header.seq is per writer: two writers of one topic (a stranger beside
// ours, or a restarted process) are accounted separately, never as ~2e9
// "lost" samples or as reordering.
TEST(StreamStats, SeqIsAccountedPerWriter) {
  StreamStats s;
  for (uint64_t k = 0; k < 10; ++k) {
    s.add_from(1, k, static_cast<nr5g::time::Ns>(k) * 10, 0, 0);
    s.add_from(2, 4'000'000'000u + k, static_cast<nr5g::time::Ns>(k) * 10 + 5, 0, 0);
  }
  s.add_from(1, 12, 200, 0, 0);  // writer 1 lost 10 and 11
  s.add_from(3, 0, 210, 0, 0);   // a restarted writer starts again at 0
  s.add_from(3, 1, 220, 0, 0);
  EXPECT_EQ(s.writers(), 3u);
  EXPECT_EQ(s.samples(), 23u);
  EXPECT_EQ(s.seq_gaps(), 2u);
  EXPECT_EQ(s.seq_out_of_order(), 0u);
}
