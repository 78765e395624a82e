// The scenario parsed once: every section into its typed configuration, the
// facts one stage needs from another's section resolved here (the epoch
// period, the range model, the antenna lever arm), every section checked
// for unknown keys. Each process and the batch runner build one RunConfig
// at start and hand each node its part; no node reads another's section.
#pragma once

#include <optional>
#include <string>
#include <vector>

// Only the configuration headers of each core: the cores themselves (Ceres,
// the EKF, the map) stay out of every TU that just needs a RunConfig.
#include "nr5g/common/scenario.hpp"
#include "nr5g/common/time.hpp"
#include "nr5g/factor_graph/smoother_config.hpp"
#include "nr5g/gnb_emulator/channel_config.hpp"
#include "nr5g/nav/ekf_config.hpp"
#include "nr5g/pru/pru_config.hpp"
#include "nr5g/radio/cells.hpp"
#include "nr5g/rem_mapper/rem_config.hpp"
#include "nr5g/robot_sim/config.hpp"
#include "nr5g/ue_receiver/ue_receiver_config.hpp"

namespace nr5g::eval {
struct PcrbModel;  // nr5g/evaluator/pcrb.hpp (include it to call pcrb_model())
}  // namespace nr5g::eval

namespace nr5g::pipeline {

struct RunConfig {
  Scenario scenario;                      ///< name, profile, robot id, seed, lever arm p_AinB
  sim::RobotSimConfig sim;                ///< robot_sim: world, trajectory, sensors
  radio::RadioConfig radio;               ///< the band, PRS and 5G epoch rate
  std::vector<radio::CellConfig> cells;   ///< the gNBs
  gnb_emulator::ChannelConfig channel;    ///< gnb_emulator's channel model
  ue_receiver::UeReceiverConfig rx;       ///< ue_receiver: ToA, multilateration
  nav::EkfConfig ekf;                     ///< pose_fusion (lever arm set)
  factor_graph::SmootherConfig smoother;  ///< factor_graph (lever arm set)
  rem_mapper::RemConfig rem;              ///< rem_mapper
  pru::PruConfig pru;                     ///< the pru process (its `pru:` section; disabled when absent)

  /// The 5G epoch period (radio.epoch_hz), ns.
  time::Ns epoch_ns() const;
  /// ue_receiver multilaterates with an unknown UE clock (TDoA): its
  /// ranges carry a common bias the smoother must estimate.
  bool tdoa() const { return rx.ls.model == ue_receiver::RangeModel::Tdoa; }
  /// The PRU gnb_emulator emulates (id, surveyed point, rate from `pru:`;
  /// its truth from channel.pru), when one is deployed.
  std::optional<gnb_emulator::PruSite> pru_site() const;
};

/// Parses every section of `scenario` once. Throws config::ConfigError
/// naming the file and key of the first problem.
RunConfig parse_run_config(const Scenario& scenario);

/// The radio-inertial PCRB model of the run (evaluator, docs/evaluation.md):
/// the trajectory, the gNBs, the channel's sync error, lever arm, duration.
eval::PcrbModel pcrb_model(const RunConfig& run);

/// load_scenario() + parse_run_config().
RunConfig load_run_config(const std::string& name_or_path, const std::string& profile);

}  // namespace nr5g::pipeline
