// The radio sections of the shipped scenarios (radio, cells, channel,
// ue_receiver) through every core that parses one: nr5g::radio, gnb_emulator
// and ue_receiver. Each test here reads the sections of more than one core,
// what RunConfig does for a run, so they live beside its tests; one core's
// section alone: tests/radio, tests/gnb_emulator, tests/ue_receiver.
#include <gtest/gtest.h>

#include "nr5g/gnb_emulator/channel_config.hpp"
#include "nr5g/ue_receiver/ue_receiver.hpp"
#include "radio_test_util.hpp"

using namespace nr5g;

namespace {
std::string error_of(const config::Node& root) {
  try {
    const radio::RadioConfig r = radio::parse_radio(root);
    radio::parse_cells(root, r);
    gnb_emulator::parse_channel(root);
    ue_receiver::parse_ue_receiver(root);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(RadioConfig, AllScenarioSnippetsParse) {
  for (const char* f : {"paper_fr1.yaml", "paper_fr2.yaml", "field_fr1.yaml", "field_fr2.yaml", "smoke.yaml"})
    EXPECT_EQ(error_of(radio::test::scenario(f)), "") << f;
  const config::Node fr2 = radio::test::scenario("paper_fr2.yaml");
  const radio::RadioConfig r = radio::parse_radio(fr2);
  EXPECT_TRUE(r.nonstandard_scs);
  EXPECT_EQ(r.numerology.scs_khz, 240);
  EXPECT_EQ(radio::parse_cells(fr2, r).size(), 5u);
  const auto ch = gnb_emulator::parse_channel(radio::test::scenario("field_fr1.yaml"));
  EXPECT_EQ(ch.taps.size(), 3u);
  EXPECT_EQ(ch.nlos_zones.size(), 2u);
  EXPECT_EQ(ch.outages.size(), 1u);
  EXPECT_TRUE(ch.shadowing);
}

TEST(RadioConfig, RejectsUnknownKey) {
  EXPECT_NE(error_of(radio::test::scenario_with("paper_fr1.yaml", "channel: {shadowng: {enabled: true}}"))
                .find("channel.shadowng"),
            std::string::npos);
  EXPECT_NE(
      error_of(radio::test::scenario_with("paper_fr1.yaml", "ue_receiver: {toa: {oversampl: 3}}")).find("oversampl"),
      std::string::npos);
}
