#include "nr5g/pru/pru_config.hpp"

namespace nr5g::pru {

PruConfig parse_pru_config(const config::Node& root, uint32_t robot_id) {
  PruConfig c;
  if (!root.has("pru")) return c;
  const config::Node p = root.child("pru");
  c.enabled = p.flag("enabled", c.enabled);
  c.id = static_cast<uint32_t>(p.integer("id", 0, 1'000'000, c.id));
  if (c.id == robot_id)
    throw config::ConfigError(p.where("id") + ": the PRU's id must differ from the robot's robot_id (" +
                              std::to_string(robot_id) + "): consumers tell the PRU's PRS apart by it");
  if (p.has("surveyed_position_m")) {
    const auto v = p.numbers("surveyed_position_m", 3, -1e5, 1e5, "m");
    c.surveyed_position_m = Eigen::Vector3d(v[0], v[1], v[2]);
  } else if (c.enabled) {
    throw config::ConfigError(p.where("surveyed_position_m") + ": required when the PRU is enabled");
  }
  c.every_n_epochs = static_cast<int>(p.integer("every_n_epochs", 1, 10000, c.every_n_epochs));
  const config::Node f = p.child_or_empty("filter");
  c.filter.initial_sigma_m = f.number("initial_sigma_m", 1e-3, 1e3, c.filter.initial_sigma_m, "m");
  c.filter.drift_sigma_m = f.number("drift_sigma_m", 0.0, 1e3, c.filter.drift_sigma_m, "m");
  c.filter.drift_time_constant_s = f.number("drift_time_constant_s", 0.1, 1e6, c.filter.drift_time_constant_s, "s");
  c.filter.range_sigma_floor_m = f.number("range_sigma_floor_m", 1e-4, 100.0, c.filter.range_sigma_floor_m, "m");
  f.check_unknown();
  const config::Node g = p.child_or_empty("gate");
  c.gate.max_nlos_score = g.number("max_nlos_score", 0.0, 1.0, c.gate.max_nlos_score);
  c.gate.innovation_sigmas = g.number("innovation_sigmas", 0.5, 100.0, c.gate.innovation_sigmas);
  c.gate.min_gnbs = static_cast<int>(g.integer("min_gnbs", 2, 64, c.gate.min_gnbs));
  g.check_unknown();
  p.check_unknown();
  return c;
}

}  // namespace nr5g::pru
