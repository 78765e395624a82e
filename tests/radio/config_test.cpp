// The radio scenario snippets parse, and bad values are refused with the key.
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
config::Node with(const std::string& file, const std::string& overlay) {
  return radio::test::scenario(file).merged_with(config::Node::from_string(overlay));
}
}  // namespace

TEST(RadioConfig, AllScenarioSnippetsParse) {
  for (const char* f : {"paper_fr1.yaml", "paper_fr2.yaml", "field_fr1.yaml",
                        "field_fr2.yaml", "smoke.yaml"})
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

// The estimator and the solver are plain keys: first_path and least_squares
// unless stated; every scenario's `paper` overlay states whole_sample and
// genetic. `ue_receiver.profile` is gone (an unknown key now).
TEST(RadioConfig, PaperOverlaySelectsWholeSampleAndGenetic) {
  for (const char* f : {"paper_fr1.yaml", "paper_fr2.yaml", "field_fr1.yaml", "field_fr2.yaml",
                        "smoke.yaml"}) {
    const std::string path = std::string(NR5G_SCENARIO_DIR) + "/" + f;
    const auto d = ue_receiver::parse_ue_receiver(load_scenario(path, "default").root);
    EXPECT_EQ(d.toa.method, ue_receiver::ToaMethod::FirstPathSubsample) << f;
    EXPECT_EQ(d.solver, ue_receiver::Solver::LeastSquares) << f;
    const auto p = ue_receiver::parse_ue_receiver(load_scenario(path, "paper").root);
    EXPECT_EQ(p.toa.method, ue_receiver::ToaMethod::WholeSamplePeak) << f;
    EXPECT_EQ(p.solver, ue_receiver::Solver::Genetic) << f;
  }
  const auto c = ue_receiver::parse_ue_receiver(
      with("paper_fr1.yaml", "ue_receiver: {toa: {method: whole_sample}, multilateration: {solver: genetic}}"));
  EXPECT_EQ(c.toa.method, ue_receiver::ToaMethod::WholeSamplePeak);
  EXPECT_EQ(c.solver, ue_receiver::Solver::Genetic);
  EXPECT_NE(error_of(with("paper_fr1.yaml", "ue_receiver: {profile: paper}")).find("ue_receiver.profile"),
            std::string::npos);
}

TEST(RadioConfig, RejectsInvalidCombSymbolsWithTheKey) {
  const std::string e = error_of(with("paper_fr1.yaml", "radio: {prs: {comb: 4, n_symbols: 6}}"));
  EXPECT_NE(e.find("radio.prs"), std::string::npos) << e;
  EXPECT_NE(e.find("(K=4, L=6)"), std::string::npos) << e;
}

TEST(RadioConfig, RejectsNonStandardScsUnlessAllowed) {
  const std::string e = error_of(with("paper_fr2.yaml", "radio: {allow_nonstandard_scs: false}"));
  EXPECT_NE(e.find("240 kHz"), std::string::npos) << e;
}

TEST(RadioConfig, RejectsCarrierOutsideBand) {
  const std::string e = error_of(with("paper_fr1.yaml", "radio: {carrier_hz: 2.6e9}"));
  EXPECT_NE(e.find("radio.carrier_hz"), std::string::npos) << e;
}

TEST(RadioConfig, RejectsUnknownKey) {
  EXPECT_NE(error_of(with("paper_fr1.yaml", "channel: {shadowng: {enabled: true}}")).find("channel.shadowng"),
            std::string::npos);
  EXPECT_NE(error_of(with("paper_fr1.yaml", "ue_receiver: {toa: {oversampl: 3}}")).find("oversampl"),
            std::string::npos);
}
