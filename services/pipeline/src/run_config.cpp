#include "nr5g/pipeline/run_config.hpp"

#include <cmath>

#include "nr5g/evaluator/pcrb.hpp"

namespace nr5g::pipeline {

time::Ns RunConfig::epoch_ns() const { return static_cast<time::Ns>(std::llround(1e9 / radio.epoch_hz)); }

std::optional<gnb_emulator::PruSite> RunConfig::pru_site() const {
  if (!pru.enabled) return std::nullopt;
  return gnb_emulator::PruSite{pru.id, pru.surveyed_position_m, pru.every_n_epochs};
}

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
              rem_mapper::parse_rem_config(root),
              pru::parse_pru_config(root, scenario.robot_id)};
  r.ekf.p_AinB = scenario.p_AinB;
  r.smoother.p_AinB = scenario.p_AinB;
  return r;
}

eval::PcrbModel pcrb_model(const RunConfig& run) {
  eval::PcrbModel m;
  m.sim = run.sim;
  for (const auto& c : run.cells) m.gnb[c.gnb_id] = c.p_GinW;
  constexpr double kC = 299792458.0;
  const gnb_emulator::ChannelConfig& ch = run.channel;
  const gnb_emulator::TimingConfig& tm = ch.timing;
  // A gNB's static Tx TEG is one more constant offset of its ranges, as
  // the static sync error: their variances add. So do the UE clock's static
  // part and the UE's Rx TEG, constants common to every range.
  m.sync_static_sigma_m = kC * 1e-9 * std::hypot(ch.sync_static_sigma_ns, tm.gnb_tx_teg_sigma_ns);
  m.sync_drift_sigma_m = kC * 1e-9 * ch.sync_drift_sigma_ns;
  m.sync_drift_tau_s = ch.sync_drift_time_constant_s;
  if (tm.ue_clock.frequency_sigma_ppb > 0.0) {
    const auto t = gnb_emulator::UeClock::transition(tm.ue_clock, time::to_sec(run.sim.imu.period_ns()));
    m.clock_phi = t.phi;
    m.clock_q = kC * kC * t.q;
    m.clock_p0 = kC * kC * gnb_emulator::UeClock::stationary_covariance(tm.ue_clock);
  }
  m.common_static_sigma_m = kC * 1e-9 * std::hypot(tm.ue_clock.offset_sigma_ns, tm.ue_rx_teg_sigma_ns);
  m.survey_horizontal_sigma_m = tm.survey_horizontal_sigma_m;
  m.survey_vertical_sigma_m = tm.survey_vertical_sigma_m;
  if (ch.los_state.enabled) {
    const radio::LogNormalStats x = gnb_emulator::nlos_excess_stats(ch, run.radio.numerology.carrier_hz);
    m.nlos_excess_sigma_m = kC * eval::nlos_shift_sigma(x.mu_lg, x.sigma_lg);
    m.nlos_excess_correlation_m = x.correlation_m;
  }
  m.p_AinB = run.scenario.p_AinB;
  if (run.scenario.duration_s > 0) m.end_ns = time::from_sec(run.scenario.duration_s);
  return m;
}

RunConfig load_run_config(const std::string& name_or_path, const std::string& profile) {
  return parse_run_config(load_scenario(name_or_path, profile));
}

}  // namespace nr5g::pipeline
