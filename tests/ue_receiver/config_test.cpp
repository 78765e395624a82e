// ue_receiver's scenario section: the estimator and the solver are plain
// keys (first_path and least_squares unless stated); every scenario's
// `paper` overlay states whole_sample and genetic. `ue_receiver.profile` is
// gone (an unknown key now).
#include <gtest/gtest.h>

#include "nr5g/common/scenario.hpp"
#include "nr5g/ue_receiver/ue_receiver.hpp"
#include "radio_test_util.hpp"

using namespace nr5g;

namespace {
std::string error_of(const config::Node& root) {
  try {
    ue_receiver::parse_ue_receiver(root);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(RadioConfig, PaperOverlaySelectsWholeSampleAndGenetic) {
  for (const char* f : {"paper_fr1.yaml", "paper_fr2.yaml", "field_fr1.yaml", "field_fr2.yaml", "smoke.yaml"}) {
    const std::string path = std::string(NR5G_SCENARIO_DIR) + "/" + f;
    const auto d = ue_receiver::parse_ue_receiver(load_scenario(path, "default").root);
    EXPECT_EQ(d.toa.method, ue_receiver::ToaMethod::FirstPathSubsample) << f;
    EXPECT_EQ(d.solver, ue_receiver::Solver::LeastSquares) << f;
    const auto p = ue_receiver::parse_ue_receiver(load_scenario(path, "paper").root);
    EXPECT_EQ(p.toa.method, ue_receiver::ToaMethod::WholeSamplePeak) << f;
    EXPECT_EQ(p.solver, ue_receiver::Solver::Genetic) << f;
  }
  const auto c = ue_receiver::parse_ue_receiver(radio::test::scenario_with(
      "paper_fr1.yaml", "ue_receiver: {toa: {method: whole_sample}, multilateration: {solver: genetic}}"));
  EXPECT_EQ(c.toa.method, ue_receiver::ToaMethod::WholeSamplePeak);
  EXPECT_EQ(c.solver, ue_receiver::Solver::Genetic);
  EXPECT_NE(error_of(radio::test::scenario_with("paper_fr1.yaml", "ue_receiver: {profile: paper}"))
                .find("ue_receiver.profile"),
            std::string::npos);
}

TEST(RadioConfig, NlosKeysReachTheEstimatorAndTheDetector) {
  const auto c = ue_receiver::parse_ue_receiver(radio::test::scenario_with(
      "rma_fr1.yaml",
      "ue_receiver: {nlos: {window_ns: 200, dynamic_range_db: 25, detector: false, flag_threshold: 0.7, "
      "logistic: {intercept: 1.5, first_path_rel_db: -0.1, strongest_delay_ns: 0.2, rms_delay_spread_ns: 0.3, "
      "log10_kurtosis: -2, snr_out_db: -0.4}}}"));
  EXPECT_EQ(c.toa.evidence_window_ns, 200.0);
  EXPECT_EQ(c.toa.evidence_dynamic_range_db, 25.0);
  EXPECT_FALSE(c.nlos.enabled);
  EXPECT_EQ(c.nlos.flag_threshold, 0.7);
  EXPECT_EQ(c.nlos.intercept, 1.5);
  const double w[] = {-0.1, 0.2, 0.3, -2.0, -0.4};
  for (int i = 0; i < ue_receiver::NlosDetectorConfig::kFeatures; ++i) EXPECT_EQ(c.nlos.weights[i], w[i]) << i;
  // Absent: the shipped (fitted) settings.
  const auto d = ue_receiver::parse_ue_receiver(radio::test::scenario("rma_fr1.yaml"));
  const ue_receiver::NlosDetectorConfig shipped;
  EXPECT_TRUE(d.nlos.enabled);
  EXPECT_EQ(d.nlos.intercept, shipped.intercept);
  for (int i = 0; i < ue_receiver::NlosDetectorConfig::kFeatures; ++i)
    EXPECT_EQ(d.nlos.weights[i], shipped.weights[i]) << i;
  // Errors name the key.
  EXPECT_NE(error_of(radio::test::scenario_with("rma_fr1.yaml", "ue_receiver: {nlos: {flag_threshold: 1.5}}"))
                .find("ue_receiver.nlos.flag_threshold"),
            std::string::npos);
  EXPECT_NE(error_of(radio::test::scenario_with("rma_fr1.yaml", "ue_receiver: {nlos: {dynamic_range_db: 1}}"))
                .find("ue_receiver.nlos.dynamic_range_db"),
            std::string::npos);
  EXPECT_NE(error_of(radio::test::scenario_with("rma_fr1.yaml", "ue_receiver: {nlos: {logistic: {snr_db: 1}}}"))
                .find("ue_receiver.nlos.logistic.snr_db"),
            std::string::npos);
}
