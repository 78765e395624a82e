#include "nr5g/pipeline/run_config.hpp"

#include <cmath>

#include "nr5g/evaluator/pcrb.hpp"

namespace nr5g::pipeline {

time::Ns RunConfig::epoch_ns() const { return static_cast<time::Ns>(std::llround(1e9 / radio.epoch_hz)); }

RunConfig parse_run_config(const Scenario& scenario) {
  const config::Node& root = scenario.root;
  const radio::RadioConfig radio = radio::parse_radio(root);
  RunConfig r{scenario,
              sim::parse_robot_sim_config(root),
              radio,
              radio::parse_cells(root, radio),
              gnb_emulator::parse_channel(root),
              ue_receiver::parse_ue_receiver(root),
              nav::parse_ekf_config(root),
              factor_graph::parse_smoother_config(root),
              rem_mapper::parse_rem_config(root)};
  r.ekf.p_AinB = scenario.p_AinB;
  r.smoother.p_AinB = scenario.p_AinB;
  return r;
}

eval::PcrbModel pcrb_model(const RunConfig& run) {
  eval::PcrbModel m;
  m.sim = run.sim;
  for (const auto& c : run.cells) m.gnb[c.gnb_id] = c.p_GinW;
  constexpr double kC = 299792458.0;
  // A gNB's static Tx TEG is one more constant offset of its ranges, as
  // the static sync error: their variances add. The UE clock, the UE's Rx
  // TEG and the survey error are not in the model: the bound stays a lower
  // bound, looser where they are on (docs/evaluation.md).
  m.sync_static_sigma_m = kC * 1e-9 *
                          std::hypot(run.channel.sync_static_sigma_ns, run.channel.timing.gnb_tx_teg_sigma_ns);
  m.sync_drift_sigma_m = kC * 1e-9 * run.channel.sync_drift_sigma_ns;
  m.sync_drift_tau_s = run.channel.sync_drift_time_constant_s;
  m.p_AinB = run.scenario.p_AinB;
  if (run.scenario.duration_s > 0) m.end_ns = time::from_sec(run.scenario.duration_s);
  return m;
}

RunConfig load_run_config(const std::string& name_or_path, const std::string& profile) {
  return parse_run_config(load_scenario(name_or_path, profile));
}

}  // namespace nr5g::pipeline
