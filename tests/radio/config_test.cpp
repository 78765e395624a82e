// The radio kernel's scenario sections (radio, cells): bad values are refused
// with the key. The sections of the gNB emulator and the UE receiver:
// tests/gnb_emulator, tests/ue_receiver; every radio section of every shipped
// scenario: tests/pipeline/radio_config_test.cpp.
#include <gtest/gtest.h>

#include "nr5g/radio/cells.hpp"
#include "radio_test_util.hpp"

using namespace nr5g;

namespace {
std::string error_of(const config::Node& root) {
  try {
    const radio::RadioConfig r = radio::parse_radio(root);
    radio::parse_cells(root, r);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(RadioConfig, RejectsInvalidCombSymbolsWithTheKey) {
  const std::string e = error_of(radio::test::scenario_with("paper_fr1.yaml", "radio: {prs: {comb: 4, n_symbols: 6}}"));
  EXPECT_NE(e.find("radio.prs"), std::string::npos) << e;
  EXPECT_NE(e.find("(K=4, L=6)"), std::string::npos) << e;
}

TEST(RadioConfig, RejectsNonStandardScsUnlessAllowed) {
  const std::string e = error_of(radio::test::scenario_with("paper_fr2.yaml", "radio: {allow_nonstandard_scs: false}"));
  EXPECT_NE(e.find("240 kHz"), std::string::npos) << e;
}

TEST(RadioConfig, RejectsCarrierOutsideBand) {
  const std::string e = error_of(radio::test::scenario_with("paper_fr1.yaml", "radio: {carrier_hz: 2.6e9}"));
  EXPECT_NE(e.find("radio.carrier_hz"), std::string::npos) << e;
}
