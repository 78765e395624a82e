// The knowledge boundary (docs/architecture.md): the emulator's `channel:`
// and `cells:` sections are the truth of the world; no receiver, estimator
// or mapper reads them. Each consumer's parser is run on every shipped
// scenario (both profiles) with the key recorder on: no key it reads may lie
// in those sections. And with those sections deleted outright, each parser
// still succeeds and the map's prior (its fingerprint) is unchanged, which
// also covers a read that bypasses the recorder. At run time: the receiver's
// measurements (ranges, NLoS evidence and score) are the same whatever the
// observations' truth says.
#include <cmath>
#include <functional>
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "measurement_compare.hpp"
#include "nr5g/common/config.hpp"
#include "nr5g/common/scenario.hpp"
#include "nr5g/factor_graph/smoother_config.hpp"
#include "nr5g/gnb_emulator/gnb_node.hpp"
#include "nr5g/nav/ekf_config.hpp"
#include "nr5g/pipeline/run_config.hpp"
#include "nr5g/pru/pru_config.hpp"
#include "nr5g/rem_mapper/rem_config.hpp"
#include "nr5g/ue_receiver/receiver_node.hpp"
#include "nr5g/ue_receiver/ue_receiver_config.hpp"

using namespace nr5g;

namespace {

const char* kScenarios[] = {"smoke",   "paper_fr1", "paper_fr2",   "field_fr1",  "field_fr2",
                            "rma_fr1", "rma_fr2",   "rma_fr1_pru", "rma_fr2_pru"};
const char* kTruth[] = {"channel", "cells"};

struct Consumer {
  const char* name;
  std::function<void(const config::Node&)> parse;
};

std::vector<Consumer> consumers() {
  return {{"ue_receiver", [](const config::Node& r) { ue_receiver::parse_ue_receiver(r); }},
          {"pose_fusion", [](const config::Node& r) { nav::parse_ekf_config(r); }},
          {"factor_graph", [](const config::Node& r) { factor_graph::parse_smoother_config(r); }},
          {"rem_mapper", [](const config::Node& r) { rem_mapper::parse_rem_config(r); }},
          {"pru", [](const config::Node& r) { pru::parse_pru_config(r, 1); }}};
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
        // A scenario without a PRU has no `pru:` for its parser to read.
        if (std::string(c.name) != "pru" || root.has("pru")) {
          EXPECT_FALSE(read.empty()) << c.name;
        }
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

namespace {

/// ue_receiver's measurements over 2 s of rma_fr1 (a straight line across
/// the field), with each observation's truth passed through `edit` first.
std::vector<radio::MeasurementEpoch> measure(const std::function<void(radio::PrsObservation&)>& edit) {
  const pipeline::RunConfig run =
      pipeline::load_run_config(std::string(NR5G_SCENARIO_DIR) + "/rma_fr1.yaml", "default");
  std::vector<radio::MeasurementEpoch> out;
  ue_receiver::ReceiverNode::Sink rx_sink;
  rx_sink.epoch = [&](const ue_receiver::ReceiverEpoch& e) { out.push_back(e.measurements); };
  ue_receiver::ReceiverNode rx(run.radio, run.rx, run.epoch_ns(), run.tdoa(), rx_sink);
  gnb_emulator::GnbNode::Sink gnb_sink;
  gnb_sink.epoch = [&](const gnb_emulator::NetworkEpoch& e) {
    for (radio::PrsObservation o : e.observations) {
      edit(o);
      rx.prs(o);
    }
    rx.close_through(e.pose.epoch_index);
  };
  gnb_emulator::GnbNode gnb(run.radio, run.cells, run.channel, run.scenario.p_AinB, gnb_sink);
  for (const auto& c : gnb.cells()) rx.cell(c, static_cast<uint32_t>(gnb.cells().size()));
  for (int64_t k = 0; k <= 200; ++k)  // 100 Hz truth, 0.5 m/s along x
    gnb.ground_truth({k * 10'000'000, Eigen::Vector3d(-30.0 + 0.005 * static_cast<double>(k), 20.0, 0.0),
                      Eigen::Quaterniond::Identity()});
  rx.flush();
  return out;
}

}  // namespace

TEST(KnowledgeBoundary, ReceiverMeasurementsDoNotDependOnTheTruth) {
  const auto plain = measure([](radio::PrsObservation&) {});
  const auto lied = measure([](radio::PrsObservation& o) {
    o.truth.nlos = !o.truth.nlos;
    o.truth.nlos_excess_s = o.truth.nlos_excess_s > 0.0 ? 0.0 : 1e-7;
    o.truth.toa_s += 1e-6;
    o.truth.range_m += 100.0;
    o.truth.snr_out_db -= 20.0;
    o.truth.snr_re_db -= 20.0;
    o.truth.range_crlb_m *= 10.0;
  });
  ASSERT_EQ(plain.size(), lied.size());
  ASSERT_GE(plain.size(), 40u);
  std::size_t scored = 0;
  for (std::size_t i = 0; i < plain.size(); ++i) {
    ASSERT_EQ(plain[i].gnbs.size(), lied[i].gnbs.size()) << i;
    for (std::size_t j = 0; j < plain[i].gnbs.size(); ++j) {
      const radio::GnbMeasurement& a = plain[i].gnbs[j];
      radio::test::expect_same_bits(a, lied[i].gnbs[j], "epoch " + std::to_string(i));
      scored += std::isfinite(a.nlos_score);
    }
  }
  EXPECT_GT(scored, plain.size() * 3);  // most ranges carry a score: the comparison is not of NaNs
}
