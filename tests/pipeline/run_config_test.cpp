// RunConfig: every section of a scenario parsed once, the facts one stage
// needs from another resolved in one place.
#include <cmath>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "nr5g/pipeline/key_reference.hpp"
#include "nr5g/pipeline/run_config.hpp"

namespace {

using nr5g::pipeline::load_run_config;

std::string error_of(const std::string& path) {
  try {
    load_run_config(path, "default");
  } catch (const nr5g::config::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(RunConfig, EveryShippedScenarioParsesInBothProfiles) {
  for (const char* name : {"smoke", "paper_fr1", "paper_fr2", "field_fr1", "field_fr2", "rma_fr1", "rma_fr2",
                           "rma_fr1_pru", "rma_fr2_pru"})
    for (const char* profile : {"default", "paper"}) {
      const auto run = load_run_config(name, profile);
      EXPECT_EQ(run.scenario.name, name);
      // A PRU where the scenario deploys one; its corrections applied only in `default` (TDoA).
      const bool pru = std::string(name).find("_pru") != std::string::npos;
      EXPECT_EQ(run.pru.enabled, pru) << name;
      EXPECT_EQ(run.pru_site().has_value(), pru) << name;
      EXPECT_EQ(run.rx.pru.enabled, pru && std::string(profile) == "default") << name << " " << profile;
      EXPECT_EQ(run.cells.size(), 5u) << name;
      EXPECT_EQ(run.smoother.coupling == nr5g::factor_graph::Coupling::Loose, std::string(profile) == "paper")
          << name << " " << profile;
    }
}

TEST(RunConfig, ResolvesWhatOneStageNeedsFromAnother) {
  const auto fr2 = load_run_config("paper_fr2", "default");
  EXPECT_EQ(fr2.epoch_ns(), static_cast<nr5g::time::Ns>(std::llround(1e9 / 35.0))) << "radio.epoch_hz: 35";
  EXPECT_FALSE(fr2.tdoa()) << "ue_receiver.multilateration.mode: toa";
  // The antenna lever arm (ue.lever_arm_m) reaches both estimators.
  EXPECT_EQ(fr2.ekf.p_AinB, fr2.scenario.p_AinB);
  EXPECT_EQ(fr2.smoother.p_AinB, fr2.scenario.p_AinB);
  EXPECT_EQ(fr2.scenario.p_AinB.z(), 1.0);
}

// Every process parses every section: a typo in one stage's section stops
// all of them at start, naming file and key.
TEST(RunConfig, ATypoInAnySectionIsReportedByName) {
  const std::string path = testing::TempDir() + "/run_config_typo.yaml";
  std::ofstream(path) << "base: " << nr5g::scenario_path("smoke") << "\nrem_mapper: {resolutoin_m: 5}\n";
  const std::string e = error_of(path);
  EXPECT_NE(e.find("rem_mapper.resolutoin_m"), std::string::npos) << e;
  EXPECT_NE(e.find("run_config_typo.yaml"), std::string::npos) << e;
}

// docs/configuration-keys.md is what the parsers read, regenerated.
TEST(KeyReference, TheCheckedInReferenceIsCurrent) {
  const std::string ref = nr5g::pipeline::key_reference(std::string(NR5G_SOURCE_DIR) + "/config/scenarios");
  for (const char* key : {"`ue_receiver.toa.oversample` | integer", "`cells[].position_m` | numbers[2]",
                          "`channel.seed` | integer", "`factor_graph.coupling` | choice", "`ue.lever_arm_m`"})
    EXPECT_NE(ref.find(key), std::string::npos) << key << "\n" << ref;
  std::ifstream in(std::string(NR5G_SOURCE_DIR) + "/docs/configuration-keys.md");
  std::stringstream doc;
  doc << in.rdbuf();
  EXPECT_EQ(doc.str(), ref) << "docs/configuration-keys.md is stale: build/bin/nr5g_config_keys > "
                               "docs/configuration-keys.md";
}
