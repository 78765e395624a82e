#include <gtest/gtest.h>

#include "nr5g/common/config.hpp"

using nr5g::config::ConfigError;
using nr5g::config::Node;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Config, OutOfRangeNamesFileKeyAndRange) {
  const Node root = Node::from_string("imu:\n  rate_hz: -5\n", "scenario.yaml");
  const std::string msg = error_of([&] { root.child("imu").number("rate_hz", 1, 2000, "Hz"); });
  EXPECT_NE(msg.find("scenario.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("imu.rate_hz"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[1, 2000]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("-5"), std::string::npos) << msg;
}

TEST(Config, WrongTypeIsReported) {
  const Node root = Node::from_string("a: {b: fast}\n");
  const std::string msg = error_of([&] { root.child("a").number("b", 0, 1); });
  EXPECT_NE(msg.find("a.b"), std::string::npos) << msg;
  EXPECT_NE(msg.find("must be a number"), std::string::npos) << msg;
  EXPECT_NE(error_of([&] { root.child("a").flag("b"); }).find("true or false"), std::string::npos);
}

TEST(Config, MissingRequiredKeyIsReported) {
  const Node root = Node::from_string("a: 1\n");
  EXPECT_NE(error_of([&] { root.text("name"); }).find("name: required key is missing"), std::string::npos);
}

TEST(Config, DefaultsApplyOnlyWhenAbsent) {
  const Node root = Node::from_string("x: 3\n");
  EXPECT_EQ(root.number("x", 0, 10, 7.0), 3.0);
  EXPECT_EQ(root.number("y", 0, 10, 7.0), 7.0);
  EXPECT_EQ(root.integer("z", 0, 10, 4), 4);
}

TEST(Config, NanAndInfAreRejected) {
  const Node root = Node::from_string("a: .nan\nb: .inf\n");
  EXPECT_NE(error_of([&] { root.number("a", -1e9, 1e9); }).find("out of range"), std::string::npos);
  EXPECT_NE(error_of([&] { root.number("b", -1e9, 1e9); }).find("out of range"), std::string::npos);
}

TEST(Config, ChoiceListsAllowedValues) {
  const Node root = Node::from_string("mode: tdao\n");
  const std::string msg = error_of([&] { root.choice("mode", {"toa", "tdoa"}); });
  EXPECT_NE(msg.find("{toa, tdoa}"), std::string::npos) << msg;
}

// pick(): a choice read into an enum, the default given as the enum value.
TEST(Config, PickMapsChoicesToValuesAndDefaultsToTheGivenValue) {
  enum class Mode { Toa, Tdoa };
  const Node root = Node::from_string("a: tdoa\nbad: tdao\n");
  EXPECT_EQ(root.pick("a", {{"toa", Mode::Toa}, {"tdoa", Mode::Tdoa}}, Mode::Toa), Mode::Tdoa);
  EXPECT_EQ(root.pick("b", {{"toa", Mode::Toa}, {"tdoa", Mode::Tdoa}}, Mode::Tdoa), Mode::Tdoa);
  EXPECT_EQ(root.pick("c", {{"toa", Mode::Toa}, {"tdoa", Mode::Tdoa}}, Mode::Toa), Mode::Toa);
  const std::string msg = error_of([&] { root.pick("bad", {{"toa", Mode::Toa}, {"tdoa", Mode::Tdoa}}, Mode::Toa); });
  EXPECT_NE(msg.find("{toa, tdoa}"), std::string::npos) << msg;
  // A default the parser cannot name is a programming error, not a config error.
  EXPECT_THROW(root.pick("c", {{"toa", Mode::Toa}}, Mode::Tdoa), std::logic_error);
  EXPECT_NO_THROW(root.check_unknown());
}

TEST(Config, DefaultNodeIsAnEmptyMap) {
  const Node n;
  EXPECT_TRUE(n.keys().empty());
  EXPECT_FALSE(n.has("x"));
  EXPECT_EQ(n.number("x", 0, 10, 4.0), 4.0);
}

TEST(Config, UnknownKeysAreReportedWithTheirPath) {
  const Node root = Node::from_string("imu:\n  rate_hz: 200\n  rat_hz: 100\n");
  const Node imu = root.child("imu");
  imu.number("rate_hz", 1, 1000);
  const std::string msg = error_of([&] { imu.check_unknown(); });
  EXPECT_NE(msg.find("imu.rat_hz"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("imu.rate_hz"), std::string::npos) << msg;
}

TEST(Config, UnknownKeysInListItemsAreReported) {
  const Node root = Node::from_string("cells:\n  - {id: 1}\n  - {id: 2, pwr: 3}\n");
  for (const Node& c : root.list("cells")) c.integer("id", 0, 10);
  const std::string msg = error_of([&] { root.check_unknown(); });
  EXPECT_NE(msg.find("cells[1].pwr"), std::string::npos) << msg;
}

TEST(Config, NumbersChecksLengthAndEachElement) {
  const Node root = Node::from_string("p: [1, 2]\nq: [1, 99, 3]\n");
  EXPECT_NE(error_of([&] { root.numbers("p", 3, 0, 10); }).find("exactly 3"), std::string::npos);
  EXPECT_NE(error_of([&] { root.numbers("q", 3, 0, 10); }).find("q[1]"), std::string::npos);
}

TEST(Config, MergeOverlaysMapsKeyByKey) {
  const Node base = Node::from_string("a: {x: 1, y: 2}\nb: 3\n");
  const Node over = Node::from_string("a: {y: 5}\n");
  const Node m = base.merged_with(over);
  EXPECT_EQ(m.child("a").number("x", 0, 10), 1.0);
  EXPECT_EQ(m.child("a").number("y", 0, 10), 5.0);
  EXPECT_EQ(m.number("b", 0, 10), 3.0);
}

TEST(Config, InvalidYamlNamesTheSource) {
  const std::string msg = error_of([] { Node::from_string("a: [1, 2\n", "broken.yaml"); });
  EXPECT_NE(msg.find("broken.yaml: invalid YAML"), std::string::npos) << msg;
  EXPECT_NE(error_of([] { Node::load_file("/nonexistent/x.yaml"); }).find("cannot open"), std::string::npos);
}
