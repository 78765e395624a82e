// The knowledge boundary (docs/architecture.md): the emulator's `channel:`
// and `cells:` sections are the truth of the world; no receiver, estimator
// or mapper reads them. Each consumer's parser is run on every shipped
// scenario (both profiles) with the key recorder on: no key it reads may lie
// in those sections. And with those sections deleted outright, each parser
// still succeeds and the map's prior (its fingerprint) is unchanged, which
// also covers a read that bypasses the recorder.
#include <functional>
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "nr5g/common/config.hpp"
#include "nr5g/common/scenario.hpp"
#include "nr5g/factor_graph/smoother_config.hpp"
#include "nr5g/nav/ekf_config.hpp"
#include "nr5g/rem_mapper/rem_config.hpp"
#include "nr5g/ue_receiver/ue_receiver_config.hpp"

using namespace nr5g;

namespace {

const char* kScenarios[] = {"smoke", "paper_fr1", "paper_fr2", "field_fr1", "field_fr2", "rma_fr1", "rma_fr2"};
const char* kTruth[] = {"channel", "cells"};

struct Consumer {
  const char* name;
  std::function<void(const config::Node&)> parse;
};

std::vector<Consumer> consumers() {
  return {{"ue_receiver", [](const config::Node& r) { ue_receiver::parse_ue_receiver(r); }},
          {"pose_fusion", [](const config::Node& r) { nav::parse_ekf_config(r); }},
          {"factor_graph", [](const config::Node& r) { factor_graph::parse_smoother_config(r); }},
          {"rem_mapper", [](const config::Node& r) { rem_mapper::parse_rem_config(r); }}};
}

/// The scenario's root without its truth sections.
config::Node without_truth(const config::Node& root) {
  YAML::Node copy = YAML::Clone(root.yaml());
  for (const char* t : kTruth) copy.remove(t);
  return config::Node::from_string(YAML::Dump(copy), "<scenario without its truth>");
}

}  // namespace

TEST(KnowledgeBoundary, NoConsumerReadsTheEmulatorsTruth) {
  for (const char* name : kScenarios)
    for (const char* profile : {"default", "paper"}) {
      const config::Node root = load_scenario(name, profile).root;
      for (const Consumer& c : consumers()) {
        std::map<std::string, config::KeyUse> read;
        config::record_keys(&read);
        c.parse(root);
        config::record_keys(nullptr);
        EXPECT_FALSE(read.empty()) << c.name;
        for (const auto& [key, use] : read)
          for (const char* t : kTruth)
            EXPECT_NE(key.rfind(std::string(t) + ".", 0), 0u)
                << c.name << " reads " << key << " of " << name << "/" << profile;
      }
    }
}

TEST(KnowledgeBoundary, ConsumersParseTheSameWithoutTheTruthSections) {
  for (const char* name : kScenarios)
    for (const char* profile : {"default", "paper"}) {
      const config::Node root = load_scenario(name, profile).root;
      const config::Node blind = without_truth(root);
      ASSERT_FALSE(blind.has("channel"));
      ASSERT_FALSE(blind.has("cells"));
      for (const Consumer& c : consumers()) EXPECT_NO_THROW(c.parse(blind)) << c.name << " " << name;
      EXPECT_EQ(rem_mapper::parse_rem_config(blind).fingerprint(), rem_mapper::parse_rem_config(root).fingerprint())
          << name << "/" << profile;
    }
}
