// WatermarkFollower: a producer's progress report is applied only once the
// outputs it had written by then have been received (docs/running.md).
#include <gtest/gtest.h>

#include <map>

#include "nr5g/common/watermark.hpp"

namespace {

using nr5g::time::Ns;
using nr5g::time::WatermarkFollower;
using nr5g::time::Written;

struct Inbox {
  std::map<std::string, uint32_t> got;  // topics read here: messages received
  std::optional<uint32_t> operator()(const std::string& topic) const {
    const auto it = got.find(topic);
    if (it == got.end()) return std::nullopt;
    return it->second;
  }
};

TEST(WatermarkFollower, AReportWaitsForTheMessagesWrittenBeforeIt) {
  WatermarkFollower f;
  Inbox in{{{"nr5g/ue_measurements", 4}}};
  f.report(100, {{"nr5g/ue_measurements", 5}});  // it had written 5: one is still on the way
  EXPECT_FALSE(f.advance(in).has_value());
  EXPECT_EQ(f.waiting(), 1u);
  in.got["nr5g/ue_measurements"] = 5;
  EXPECT_EQ(f.advance(in), std::optional<Ns>(100));
  EXPECT_EQ(f.waiting(), 0u);
  EXPECT_FALSE(f.advance(in).has_value());  // applied once
}

TEST(WatermarkFollower, TopicsNotReadHereAreNotWaitedFor) {
  WatermarkFollower f;
  Inbox in{{{"nr5g/ue_measurements", 2}}};
  f.report(7, {{"nr5g/ue_fix", 900}, {"nr5g/ue_measurements", 2}});
  EXPECT_EQ(f.advance(in), std::optional<Ns>(7));
}

TEST(WatermarkFollower, EveryTopicReadMustBeComplete) {
  WatermarkFollower f;
  Inbox in{{{"a", 3}, {"b", 0}}};
  f.report(7, {{"a", 3}, {"b", 1}});
  EXPECT_FALSE(f.advance(in).has_value());
  in.got["b"] = 1;
  EXPECT_EQ(f.advance(in), std::optional<Ns>(7));
}

TEST(WatermarkFollower, TheNewestCompleteReportWinsAndOlderOnesGo) {
  WatermarkFollower f;
  Inbox in{{{"a", 0}}};
  f.report(10, {{"a", 1}});
  f.report(20, {{"a", 2}});
  f.report(30, {{"a", 3}});
  in.got["a"] = 2;
  EXPECT_EQ(f.advance(in), std::optional<Ns>(20));
  EXPECT_EQ(f.waiting(), 1u);
  EXPECT_EQ(f.oldest_waiting(), 30);
  in.got["a"] = 3;
  EXPECT_EQ(f.advance(in), std::optional<Ns>(30));
}

TEST(WatermarkFollower, AReportWithNothingWrittenAppliesAtOnce) {
  WatermarkFollower f;
  f.report(-1, {});  // the ready sample
  EXPECT_EQ(f.advance(Inbox{}), std::optional<Ns>(-1));
}

TEST(WatermarkFollower, ResetForgetsTheOldWritersPromises) {
  WatermarkFollower f;
  Inbox in{{{"a", 0}}};
  f.report(10, {{"a", 50}});  // a writer that is gone
  f.reset();
  f.report(11, {{"a", 0}});  // its restart has written nothing yet
  EXPECT_EQ(f.advance(in), std::optional<Ns>(11));
}

}  // namespace
