// parse_rem_config: the `rem_mapper:` section (docs/rem_mapper.md, "Configuration").
#include <cmath>
#include <cstdio>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "nr5g/rem_mapper/rem_mapper.hpp"

namespace nr5g::rem_mapper {
namespace {

using config::ConfigError;
using config::Node;

// Sections owned by other processes are read through yaml-cpp directly, so
// that reading them does not register them for this process's check_unknown
// (their owners validate them).
template <typename T>
bool foreign(const YAML::Node& n, T* out) {
  try {
    if (!n || !n.IsDefined() || n.IsNull()) return false;
    *out = n.as<T>();
    return true;
  } catch (const YAML::Exception&) {
    return false;
  }
}

YAML::Node at(const YAML::Node& root, std::initializer_list<const char*> keys) {
  YAML::Node n;
  n.reset(root);
  for (const char* k : keys) {
    const YAML::Node cur = n;  // const: operator[] never inserts
    if (!cur.IsMap() || !cur[k]) return YAML::Node();
    n.reset(cur[k]);  // reset, not '=': assignment would overwrite the tree
  }
  return n;
}

std::string fmt(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

}  // namespace

const char* to_string(Interpolator i) { return i == Interpolator::Idw ? "idw" : "kriging"; }
const char* to_string(Profile p) { return p == Profile::Paper ? "paper" : "default"; }

std::string RemConfig::fingerprint() const {
  // Everything that shapes the stored content or its meaning: the prior
  // model and the grid. Solver settings are not part of the map.
  std::ostringstream s;
  s << "path_loss=" << radio::to_string(path_loss) << ";rma_building_height_m=" << fmt(rma.building_height_m)
    << ";rma_street_width_m=" << fmt(rma.street_width_m) << ";ue_height_m=" << fmt(ue_height_m)
    << ";tap_power_linear=" << fmt(tap_power_linear) << ";resolution_m=" << fmt(resolution_m)
    << ";interpolator=" << to_string(interpolator) << ";rssi_sigma_db=" << fmt(rssi_sigma_db)
    << ";idw_power=" << fmt(idw_power) << ";idw_radius_m=" << fmt(idw_radius_m)
    << ";idw_prior_distance_m=" << fmt(idw_prior_distance_m) << ";kriging_sigma_db=" << fmt(kriging_sigma_db)
    << ";kriging_correlation_m=" << fmt(kriging_correlation_m) << ";kriging_radius_m=" << fmt(kriging_radius_m)
    << ";kriging_neighbours=" << kriging_neighbours;
  return s.str();
}

RemConfig parse_rem_config(const Node& root) {
  RemConfig c;
  const YAML::Node& y = root.yaml();

  // Defaults from the robot's own sections (the antenna height, the field).
  // Never from the emulator's `channel:` or `cells:`: the map's prior model is
  // this section's own statement (tests/pipeline/knowledge_boundary_test.cpp).
  std::vector<double> lever;
  if (foreign(at(y, {"ue", "lever_arm_m"}), &lever) && lever.size() == 3) c.ue_height_m = lever[2];
  std::vector<double> fx, fy;
  if (foreign(at(y, {"world", "field_x_m"}), &fx) && fx.size() == 2) {
    c.field_m[0] = fx[0];
    c.field_m[1] = fx[1];
  }
  if (foreign(at(y, {"world", "field_y_m"}), &fy) && fy.size() == 2) {
    c.field_m[2] = fy[0];
    c.field_m[3] = fy[1];
  }

  const Node n = root.child_or_empty("rem_mapper");
  // The algorithm (docs/rem_mapper.md); the interpolator is its own key.
  c.profile = n.pick("profile", {{"default", Profile::Default}, {"paper", Profile::Paper}}, c.profile);
  if (n.has("area") && n.yaml()["area"].IsSequence()) {
    const std::vector<double> a = n.numbers("area", 4, -1e6, 1e6, "m");
    if (!(a[0] < a[1] && a[2] < a[3]))
      throw ConfigError(n.where("area") + ": must be [x0, x1, y0, y1] with x0 < x1, y0 < y1");
    c.area_auto = false;
    for (int i = 0; i < 4; ++i) c.area_m[i] = a[static_cast<std::size_t>(i)];
  } else if (n.has("area")) {
    n.choice("area", {"auto"});
  }
  c.margin_m = n.number("margin_m", 0.0, 1e4, c.margin_m, "m");
  c.resolution_m = n.number("resolution_m", 0.25, 100.0, c.resolution_m, "m");
  c.tile_cells = static_cast<uint32_t>(n.integer("tile_cells", 1, 64, c.tile_cells));

  const Node pl = n.child_or_empty("path_loss");
  const std::string model =
      pl.choice("model", {"eq13", "uma_los", "uma_nlos", "rma_los", "rma_nlos"}, radio::to_string(c.path_loss));
  c.path_loss = radio::path_loss_model_from_string(model);
  c.rma.building_height_m = pl.number("building_height_m", 5.0, 50.0, c.rma.building_height_m, "m");
  c.rma.street_width_m = pl.number("street_width_m", 5.0, 50.0, c.rma.street_width_m, "m");
  c.ue_height_m = n.number("ue_height_m", 0.0, 100.0, c.ue_height_m, "m");
  // The diffuse taps the prior assumes after the first path (dB re it):
  // the mean RSSI sums all of them.
  if (n.has("multipath_taps_db"))
    for (double p : n.numbers("multipath_taps_db", 0, -60.0, 10.0, "dB"))
      c.tap_power_linear += std::pow(10.0, p / 10.0);

  c.rssi_sigma_db = n.number("rssi_sigma_db", 0.1, 30.0, c.rssi_sigma_db, "dB");
  if (n.has("rssi_range_dbm")) {
    const std::vector<double> r = n.numbers("rssi_range_dbm", 2, -300.0, 100.0, "dBm");
    if (!(r[0] < r[1])) throw ConfigError(n.where("rssi_range_dbm") + ": must be [min, max]");
    c.rssi_min_dbm = r[0];
    c.rssi_max_dbm = r[1];
  }

  c.interpolator =
      n.pick("interpolator", {{"idw", Interpolator::Idw}, {"kriging", Interpolator::Kriging}}, c.interpolator);
  const Node idw = n.child_or_empty("idw");
  c.idw_power = idw.number("power", 0.5, 6.0, c.idw_power);
  c.idw_radius_m = idw.number("radius_m", 1.0, 1e4, c.idw_radius_m, "m");
  c.idw_prior_distance_m = idw.number("prior_distance_m", 0.1, 1e4, c.idw_prior_distance_m, "m");
  const Node kr = n.child_or_empty("kriging");
  c.kriging_sigma_db = kr.number("sigma_db", 0.0, 30.0, c.kriging_sigma_db, "dB");
  c.kriging_correlation_m = kr.number("correlation_m", 0.0, 1e4, c.kriging_correlation_m, "m");
  c.kriging_radius_m = kr.number("radius_m", 1.0, 1e4, c.kriging_radius_m, "m");
  c.kriging_neighbours = static_cast<uint32_t>(kr.integer("neighbours", 1, 128, c.kriging_neighbours));

  const Node so = n.child_or_empty("solver");
  c.search_radius_m = so.number("search_radius_m", 0.5, 1e4, c.search_radius_m, "m");
  c.grid_step_m = so.number("grid_step_m", 0.05, 100.0, c.grid_step_m, "m");
  if (c.grid_step_m > c.search_radius_m)
    throw ConfigError(so.where("grid_step_m") + ": must not exceed search_radius_m");
  c.min_gnbs = static_cast<uint32_t>(so.integer("min_gnbs", 1, 64, c.min_gnbs));
  const Node ga = n.child_or_empty("ga");
  c.ga_population = static_cast<uint32_t>(ga.integer("population", 4, 100000, c.ga_population));
  c.ga_elite_fraction = ga.number("elite_fraction", 0.0, 0.5, c.ga_elite_fraction);
  c.ga_generations = static_cast<uint32_t>(ga.integer("generations", 1, 10000, c.ga_generations));
  c.ga_crossover_fraction = ga.number("crossover_fraction", 0.0, 1.0, c.ga_crossover_fraction);

  c.rssi_pose_hz = n.number("rssi_pose_hz", 0.01, 1000.0, c.rssi_pose_hz, "Hz");
  c.publish_hz = n.number("publish_hz", 0.01, 1000.0, c.publish_hz, "Hz");
  c.max_pose_gap_s = n.number("max_pose_gap_s", 0.0, 10.0, c.max_pose_gap_s, "s");
  c.pose_buffer_s = n.number("pose_buffer_s", 0.1, 60.0, c.pose_buffer_s, "s");
  c.z_variance_m2 = n.number("z_variance_m2", 1e-4, 1e6, c.z_variance_m2, "m^2");
  n.check_unknown();
  return c;
}

}  // namespace nr5g::rem_mapper
