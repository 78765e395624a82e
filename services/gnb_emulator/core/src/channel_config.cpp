#include "nr5g/gnb_emulator/channel_config.hpp"

#include <stdexcept>

namespace nr5g::gnb_emulator {
namespace {

std::vector<uint32_t> gnb_ids(const config::Node& n) {
  std::vector<uint32_t> ids;
  if (!n.has("gnb_ids")) return ids;  // all gNBs
  for (double v : n.numbers("gnb_ids", 0, 0.0, 1e9)) ids.push_back(static_cast<uint32_t>(v));
  return ids;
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
  c.check_unknown();
  return out;
}

}  // namespace nr5g::gnb_emulator
