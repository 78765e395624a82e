// The pru process's configuration (the scenario's `pru:` section): where the
// PRU was surveyed, how often it is observed, and its own filter and gate
// settings (chosen on tuning seeds; never read from `channel:`).
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "nr5g/common/config.hpp"

namespace nr5g::pru {

struct PruFilterConfig {
  double initial_sigma_m = 1.5;         // prior σ of a gNB's static offset (sync + Tx TEG), m
  double drift_sigma_m = 0.3;           // stationary σ of its slow Gauss-Markov drift, m
  double drift_time_constant_s = 60.0;  // τ of that drift
  double range_sigma_floor_m = 0.05;    // floor of a PRU range's σ (the estimator's bound is optimistic)
};

struct PruGateConfig {
  double max_nlos_score = 0.5;     // a range the NLoS detector scores at or above: not used
  double innovation_sigmas = 4.0;  // |innovation| above this many σ: not used
  int min_gnbs = 3;                // fewer usable ranges in an epoch: no update (the common clock is unknown)
};

struct PruConfig {
  bool enabled = false;
  uint32_t id = 900;  // the robot_id of its PRS and the key of its corrections
  Eigen::Vector3d surveyed_position_m = Eigen::Vector3d::Zero();
  int every_n_epochs = 25;  // observed on every Nth PRS epoch (25: 1 Hz at FR1)
  PruFilterConfig filter;
  PruGateConfig gate;
};

/// Reads `pru:` from the scenario root (absent: disabled) and calls
/// check_unknown() on it. `robot_id`: the robot's, which the PRU's id must
/// not equal.
PruConfig parse_pru_config(const config::Node& root, uint32_t robot_id);

}  // namespace nr5g::pru
