#include "nr5g/gnb_emulator/channel_config.hpp"

#include <stdexcept>

#include "nr5g/robot_sim/config.hpp"

namespace nr5g::gnb_emulator {
namespace {

std::vector<uint32_t> gnb_ids(const config::Node& n) {
  std::vector<uint32_t> ids;
  if (!n.has("gnb_ids")) return ids;  // all gNBs
  for (double v : n.numbers("gnb_ids", 0, 0.0, 1e9)) ids.push_back(static_cast<uint32_t>(v));
  return ids;
}

// The barn's footprint as robot_sim reads it (world.barn_x_m, barn_y_m; its
// defaults when absent), so that the radio and the robot share one world.
Blocker world_barn(const config::Node& root, double height_m) {
  const sim::WorldConfig defaults;
  Blocker b{defaults.barn_x_min_m, defaults.barn_x_max_m, defaults.barn_y_min_m, defaults.barn_y_max_m, -1e4, height_m};
  const config::Node w = root.child_or_empty("world");
  if (w.has("barn_x_m")) {
    const auto x = w.numbers("barn_x_m", 2, -1e5, 1e5, "m");
    b.x_lo_m = x[0];
    b.x_hi_m = x[1];
  }
  if (w.has("barn_y_m")) {
    const auto y = w.numbers("barn_y_m", 2, -1e5, 1e5, "m");
    b.y_lo_m = y[0];
    b.y_hi_m = y[1];
  }
  return b;
}

void parse_los_state(const config::Node& root, const config::Node& c, ChannelConfig& out) {
  out.environment =
      c.pick("environment", {{"rma", radio::Environment::Rma}, {"uma", radio::Environment::Uma}}, out.environment);
  LosStateConfig& l = out.los_state;
  const config::Node n = c.child_or_empty("los_state");
  l.enabled = n.flag("enabled", l.enabled);
  l.stochastic = n.flag("stochastic", l.stochastic);
  l.correlation_m = n.number("correlation_m", 0.0, 1000.0, l.correlation_m, "m");
  l.sinusoids = static_cast<int>(n.integer("sinusoids", 8, 1024, l.sinusoids));
  l.barn_height_m = n.number("barn_height_m", 0.0, 100.0, l.barn_height_m, "m");
  if (l.barn_height_m > 0.0) l.blockers.push_back(world_barn(root, l.barn_height_m));
  if (n.has("blockers"))
    for (const config::Node& b : n.list("blockers")) {
      const auto x = b.numbers("x_m", 2, -1e5, 1e5, "m");
      const auto y = b.numbers("y_m", 2, -1e5, 1e5, "m");
      if (x[0] >= x[1] || y[0] >= y[1])
        throw config::ConfigError(b.where("x_m") + ": blocker bounds must be [low, high]");
      l.blockers.push_back({x[0], x[1], y[0], y[1], -1e4, b.number("height_m", 0.1, 1000.0, "m")});
      b.check_unknown();
    }
  l.blockers_diffract = n.flag("blockers_diffract", l.blockers_diffract);
  const config::Node e = n.child_or_empty("excess_delay");
  l.excess_lg_mu = e.number("lg_mu", -12.0, 0.0, l.excess_lg_mu, "log10(s)");
  l.excess_lg_sigma = e.number("lg_sigma", -1.0, 3.0, l.excess_lg_sigma, "log10(s)");
  l.excess_correlation_m = e.number("correlation_m", 0.0, 1000.0, l.excess_correlation_m, "m");
}

void parse_multipath(const config::Node& mp, ChannelConfig& out) {
  out.multipath = mp.pick("model", {{"taps", MultipathModel::Taps}, {"tdl", MultipathModel::Tdl}}, out.multipath);
  const config::Node t = mp.child_or_empty("tdl");
  out.tdl.los_profile =
      t.pick("los_profile", {{"tdl_d", TdlProfile::D}, {"tdl_e", TdlProfile::E}}, out.tdl.los_profile);
  out.tdl.nlos_profile =
      t.pick("nlos_profile", {{"tdl_a", TdlProfile::A}, {"tdl_b", TdlProfile::B}, {"tdl_c", TdlProfile::C}},
             out.tdl.nlos_profile);
  out.tdl.delay_spread_ns = t.number("delay_spread_ns", 0.0, 5000.0, out.tdl.delay_spread_ns, "ns");
  out.tdl.k_factor_db = t.number("k_factor_db", -100.0, 40.0, out.tdl.k_factor_db, "dB");
  out.tdl.k_factor_from_table = t.flag("k_factor_from_table", out.tdl.k_factor_from_table);
}

}  // namespace

ChannelConfig parse_channel(const config::Node& root) {
  const config::Node c = root.child("channel");
  ChannelConfig out;
  out.mode =
      c.pick("mode", {{"waveform", EmulationMode::Waveform}, {"measurement", EmulationMode::Measurement}}, out.mode);
  out.seed = static_cast<uint64_t>(c.integer("seed", 0, int64_t{1} << 62, static_cast<int64_t>(out.seed)));

  const config::Node pl = c.child("path_loss");
  out.path_loss =
      radio::path_loss_model_from_string(pl.choice("model", {"eq13", "uma_los", "uma_nlos", "rma_los", "rma_nlos"}));
  out.rma.building_height_m = pl.number("building_height_m", 5.0, 50.0, out.rma.building_height_m, "m");
  out.rma.street_width_m = pl.number("street_width_m", 5.0, 50.0, out.rma.street_width_m, "m");

  const config::Node sf = c.child_or_empty("shadowing");
  out.shadowing = sf.flag("enabled", out.shadowing);
  out.shadow_sigma_db = sf.number("sigma_db", 0.0, 20.0, out.shadow_sigma_db, "dB");
  out.shadow_correlation_m = sf.number("correlation_m", 0.0, 1000.0, out.shadow_correlation_m, "m");
  out.shadow_sinusoids = static_cast<int>(sf.integer("sinusoids", 8, 1024, out.shadow_sinusoids));

  const config::Node mp = c.child_or_empty("multipath");
  if (mp.has("taps"))
    for (const config::Node& t : mp.list("taps")) {
      MultipathTap tap;
      tap.delay_ns = t.number("delay_ns", 0.1, 5000.0, "ns");
      tap.power_db = t.number("power_db", -60.0, 10.0, "dB");
      t.check_unknown();
      out.taps.push_back(tap);
    }
  parse_multipath(mp, out);

  const config::Node se = c.child_or_empty("sync_error");
  out.sync_static_sigma_ns = se.number("static_sigma_ns", 0.0, 1000.0, out.sync_static_sigma_ns, "ns");
  out.sync_drift_sigma_ns = se.number("drift_sigma_ns", 0.0, 1000.0, out.sync_drift_sigma_ns, "ns");
  out.sync_drift_time_constant_s = se.number("drift_time_constant_s", 0.1, 1e6, out.sync_drift_time_constant_s, "s");

  if (c.has("nlos_zones"))
    for (const config::Node& z : c.list("nlos_zones")) {
      NlosZone zone;
      const auto x = z.numbers("x_m", 2, -1e5, 1e5, "m");
      const auto y = z.numbers("y_m", 2, -1e5, 1e5, "m");
      if (x[0] >= x[1] || y[0] >= y[1]) throw config::ConfigError(z.where("x_m") + ": zone bounds must be [low, high]");
      zone.x_lo_m = x[0];
      zone.x_hi_m = x[1];
      zone.y_lo_m = y[0];
      zone.y_hi_m = y[1];
      zone.gnb_ids = gnb_ids(z);
      zone.excess_delay_ns = z.number("excess_delay_ns", 0.0, 5000.0, "ns");
      zone.extra_loss_db = z.number("extra_loss_db", 0.0, 80.0, "dB");
      z.check_unknown();
      out.nlos_zones.push_back(zone);
    }

  if (c.has("outages"))
    for (const config::Node& o : c.list("outages")) {
      Outage outage;
      outage.start_s = o.number("start_s", 0.0, 1e7, "s");
      outage.duration_s = o.number("duration_s", 0.0, 1e7, "s");
      outage.gnb_ids = gnb_ids(o);
      o.check_unknown();
      out.outages.push_back(outage);
    }

  out.rssi_noise_db = c.number("rssi_noise_db", 0.0, 30.0, "dB");
  out.timing = parse_timing(c);
  out.pru = parse_pru_truth(c);
  out.rssi_fast_fading = c.flag("rssi_fast_fading", out.rssi_fast_fading);
  parse_los_state(root, c, out);
  c.check_unknown();
  return out;
}

radio::LogNormalStats nlos_excess_stats(const ChannelConfig& channel, double carrier_hz) {
  const LosStateConfig& ls = channel.los_state;
  radio::LogNormalStats st = radio::delay_spread_stats(channel.environment, false, carrier_hz);
  if (ls.excess_lg_mu < 0.0) st.mu_lg = ls.excess_lg_mu;
  if (ls.excess_lg_sigma >= 0.0) st.sigma_lg = ls.excess_lg_sigma;
  if (ls.excess_correlation_m > 0.0) st.correlation_m = ls.excess_correlation_m;
  return st;
}

}  // namespace nr5g::gnb_emulator
