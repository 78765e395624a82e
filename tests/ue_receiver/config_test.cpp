// ue_receiver's scenario section: the paper profile.
#include <gtest/gtest.h>

#include "nr5g/ue_receiver/ue_receiver.hpp"
#include "radio_test_util.hpp"

using namespace nr5g;

namespace {
config::Node with(const std::string& file, const std::string& overlay) {
  return radio::test::scenario(file).merged_with(config::Node::from_string(overlay));
}
}  // namespace

TEST(RadioConfig, ProfilePaperSelectsWholeSampleAndGenetic) {
  const auto c = ue_receiver::parse_ue_receiver(with("paper_fr1.yaml", "ue_receiver: {profile: paper}"));
  EXPECT_EQ(c.toa.method, ue_receiver::ToaMethod::WholeSamplePeak);
  EXPECT_EQ(c.solver, ue_receiver::Solver::Genetic);
}
