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
