// rma_fr1_pru, optionally without NLoS and multipath (a clean world: the
// timing errors, the UE and PRU clocks and the survey errors only).
#pragma once

#include <string>

#include "nr5g/common/scenario.hpp"
#include "nr5g/pipeline/run_config.hpp"

namespace nr5g::pru::test {

inline pipeline::RunConfig world(const std::string& overlay = "", bool clean = true) {
  Scenario s = load_scenario("rma_fr1_pru", "default");
  std::string o =
      clean ? "channel: {los_state: {enabled: false}, multipath: {model: taps, taps: []}, rssi_fast_fading: false}\n"
            : "";
  if (!overlay.empty()) s.root = s.root.merged_with(config::Node::from_string(overlay));
  if (!o.empty()) s.root = s.root.merged_with(config::Node::from_string(o));
  return pipeline::parse_run_config(s);
}

}  // namespace nr5g::pru::test
