#include <cmath>

#include "nr5g/ue_receiver/ue_receiver.hpp"

namespace nr5g::ue_receiver {

// Every default is the member initialiser of the config structs
// (ue_receiver.hpp, toa_estimator.hpp, genetic_fix.hpp, nav/multilateration.hpp):
// each key falls back to the value the member already holds.
UeReceiverConfig parse_ue_receiver(const config::Node& root) {
  const config::Node u = root.child("ue_receiver");
  UeReceiverConfig c;
  if (u.has("initial_position_m")) {
    const auto p = u.numbers("initial_position_m", 3, -1e5, 1e5, "m");
    c.initial_position_m = Eigen::Vector3d(p[0], p[1], p[2]);
  }
  c.min_gnbs = static_cast<int>(u.integer("min_gnbs", 3, 64, c.min_gnbs));
  c.seed = static_cast<uint64_t>(u.integer("seed", 0, int64_t{1} << 62, static_cast<int64_t>(c.seed)));

  // The gate's keys are in ms, the members in ns (whole ms: the division is exact).
  const config::Node g = u.child_or_empty("gate");
  c.max_age_ns =
      static_cast<int64_t>(1e6 * g.number("max_age_ms", 1.0, 1e5, static_cast<double>(c.max_age_ns) / 1e6, "ms"));
  c.max_future_ns =
      static_cast<int64_t>(1e6 * g.number("max_future_ms", 0.0, 1e4, static_cast<double>(c.max_future_ns) / 1e6, "ms"));

  const config::Node t = u.child_or_empty("toa");
  c.toa.method =
      t.pick("method", {{"first_path", ToaMethod::FirstPathSubsample}, {"whole_sample", ToaMethod::WholeSamplePeak}},
             c.toa.method);
  c.toa.oversample = static_cast<int>(t.integer("oversample", 1, 64, c.toa.oversample));
  c.toa.first_path_rel_db = t.number("first_path_rel_db", 0.0, 40.0, c.toa.first_path_rel_db, "dB");
  c.toa.first_path_snr_db = t.number("first_path_snr_db", 0.0, 40.0, c.toa.first_path_snr_db, "dB");
  c.toa.search_back_ns = t.number("search_back_ns", 0.0, 5000.0, c.toa.search_back_ns, "ns");
  c.toa.search_window_ns = t.number("search_window_ns", 0.0, 1e5, c.toa.search_window_ns, "ns");
  c.toa.refine_iterations = static_cast<int>(t.integer("refine_iterations", 0, 50, c.toa.refine_iterations));
  c.toa.min_snr_db = t.number("min_snr_db", -20.0, 60.0, c.toa.min_snr_db, "dB");
  c.toa.range_sigma_floor_m = t.number("range_sigma_floor_m", 1e-4, 100.0, c.toa.range_sigma_floor_m, "m");

  // NLoS evidence and its detector (docs/radio.md, "NLoS evidence").
  const config::Node nl = u.child_or_empty("nlos");
  c.toa.evidence_window_ns = nl.number("window_ns", 10.0, 5000.0, c.toa.evidence_window_ns, "ns");
  c.toa.evidence_dynamic_range_db = nl.number("dynamic_range_db", 3.0, 60.0, c.toa.evidence_dynamic_range_db, "dB");
  c.nlos.enabled = nl.flag("detector", c.nlos.enabled);
  const config::Node lg = nl.child_or_empty("logistic");
  c.nlos.intercept = lg.number("intercept", -1e3, 1e3, c.nlos.intercept);
  const char* units[NlosDetectorConfig::kFeatures] = {"1/dB", "1/ns", "1/ns", "1/decade", "1/dB"};
  for (int i = 0; i < NlosDetectorConfig::kFeatures; ++i)
    c.nlos.weights[i] = lg.number(kNlosFeatureNames[i], -1e3, 1e3, c.nlos.weights[i], units[i]);
  c.nlos.flag_threshold = nl.number("flag_threshold", 0.0, 1.0, c.nlos.flag_threshold);

  const config::Node m = u.child_or_empty("multilateration");
  c.solver = m.pick("solver", {{"least_squares", Solver::LeastSquares}, {"genetic", Solver::Genetic}}, c.solver);
  c.ls.model = m.pick("mode", {{"toa", RangeModel::Toa}, {"tdoa", RangeModel::Tdoa}}, c.ls.model);
  c.ls.huber_k = m.number("huber_k", 0.0, 100.0, c.ls.huber_k);
  c.ls.max_iterations = static_cast<int>(m.integer("max_iterations", 1, 500, c.ls.max_iterations));
  c.nlos_weighting = nav::parse_nlos_weighting(m.child_or_empty("nlos_weighting"), c.nlos_weighting);
  const config::Node z = m.child_or_empty("z_prior");
  c.z_prior_mode = z.pick("mode", {{"fixed", ZPriorMode::Fixed}, {"last_fix", ZPriorMode::LastFix}}, c.z_prior_mode);
  c.z_prior_m = z.number("z_m", -1e4, 1e4, c.z_prior_m, "m");
  c.ls.z_prior_sigma_m = z.number("sigma_m", 0.0, 1e4, c.ls.z_prior_sigma_m, "m");

  const config::Node ga = u.child_or_empty("ga");
  c.ga.population = static_cast<int>(ga.integer("population", 4, 100000, c.ga.population));
  c.ga.elite_fraction = ga.number("elite_fraction", 0.0, 0.5, c.ga.elite_fraction);
  c.ga.crossover_fraction = ga.number("crossover_fraction", 0.0, 1.0, c.ga.crossover_fraction);
  c.ga.generations = static_cast<int>(ga.integer("generations", 1, 100000, c.ga.generations));
  c.ga.stall_generations = static_cast<int>(ga.integer("stall_generations", 1, 100000, c.ga.stall_generations));
  c.ga.search_radius_m = ga.number("search_radius_m", 0.1, 1e5, c.ga.search_radius_m, "m");
  if (ga.has("z_range_m")) {
    const auto zr = ga.numbers("z_range_m", 2, -1e4, 1e4, "m");
    if (zr[0] >= zr[1]) throw config::ConfigError(ga.where("z_range_m") + ": must be [low, high]");
    c.ga.z_lo_m = zr[0];
    c.ga.z_hi_m = zr[1];
  }
  c.ga.fitness_cov_scale = ga.number("fitness_cov_scale", 1e-6, 1e6, c.ga.fitness_cov_scale);
  c.ga.sigma_floor_m = ga.number("sigma_floor_m", 1e-4, 100.0, c.ga.sigma_floor_m, "m");
  c.pru = parse_pru_corrections(u, c.solver == Solver::LeastSquares && c.ls.model == RangeModel::Tdoa);
  u.check_unknown();
  return c;
}

}  // namespace nr5g::ue_receiver
