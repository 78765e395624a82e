#include <cmath>

#include "nr5g/ue_receiver/ue_receiver.hpp"

namespace nr5g::ue_receiver {

UeReceiverConfig parse_ue_receiver(const config::Node& root) {
  const config::Node u = root.child("ue_receiver");
  UeReceiverConfig c;
  c.profile = u.choice("profile", {"default", "paper"}, "default") == "paper" ? Profile::Paper
                                                                             : Profile::Default;
  const bool paper = c.profile == Profile::Paper;
  if (u.has("initial_position_m")) {
    const auto p = u.numbers("initial_position_m", 3, -1e5, 1e5, "m");
    c.initial_position_m = Eigen::Vector3d(p[0], p[1], p[2]);
  }
  c.min_gnbs = static_cast<int>(u.integer("min_gnbs", 3, 64, 3));
  c.seed = static_cast<uint64_t>(u.integer("seed", 0, int64_t{1} << 62, 7));

  const config::Node g = u.child_or_empty("gate");
  c.max_age_ns = static_cast<int64_t>(1e6 * g.number("max_age_ms", 1.0, 1e5, 200.0, "ms"));
  c.max_future_ns = static_cast<int64_t>(1e6 * g.number("max_future_ms", 0.0, 1e4, 5.0, "ms"));

  const config::Node t = u.child_or_empty("toa");
  c.toa.method = t.choice("method", {"first_path", "whole_sample"},
                          paper ? "whole_sample" : "first_path") == "whole_sample"
                     ? ToaMethod::WholeSamplePeak
                     : ToaMethod::FirstPathSubsample;
  c.toa.oversample = static_cast<int>(t.integer("oversample", 1, 64, 2));
  c.toa.first_path_rel_db = t.number("first_path_rel_db", 0.0, 40.0, 10.0, "dB");
  c.toa.first_path_snr_db = t.number("first_path_snr_db", 0.0, 40.0, 12.0, "dB");
  c.toa.search_back_ns = t.number("search_back_ns", 0.0, 5000.0, 300.0, "ns");
  c.toa.search_window_ns = t.number("search_window_ns", 0.0, 1e5, 500.0, "ns");
  c.toa.refine_iterations = static_cast<int>(t.integer("refine_iterations", 0, 50, 4));
  c.toa.min_snr_db = t.number("min_snr_db", -20.0, 60.0, 10.0, "dB");
  c.toa.range_sigma_floor_m = t.number("range_sigma_floor_m", 1e-4, 100.0, 0.01, "m");

  const config::Node m = u.child_or_empty("multilateration");
  c.solver = m.choice("solver", {"least_squares", "genetic"},
                      paper ? "genetic" : "least_squares") == "genetic"
                 ? Solver::Genetic
                 : Solver::LeastSquares;
  c.ls.model = m.choice("mode", {"toa", "tdoa"}, "toa") == "tdoa" ? RangeModel::Tdoa
                                                                  : RangeModel::Toa;
  c.ls.huber_k = m.number("huber_k", 0.0, 100.0, 0.0);
  c.ls.max_iterations = static_cast<int>(m.integer("max_iterations", 1, 500, 20));
  const config::Node z = m.child_or_empty("z_prior");
  c.z_prior_mode = z.choice("mode", {"fixed", "last_fix"}, "fixed") == "last_fix"
                       ? ZPriorMode::LastFix
                       : ZPriorMode::Fixed;
  c.z_prior_m = z.number("z_m", -1e4, 1e4, 1.0, "m");
  c.ls.z_prior_sigma_m = z.number("sigma_m", 0.0, 1e4, 0.1, "m");

  const config::Node ga = u.child_or_empty("ga");
  c.ga.population = static_cast<int>(ga.integer("population", 4, 100000, 200));
  c.ga.elite_fraction = ga.number("elite_fraction", 0.0, 0.5, 0.05);
  c.ga.crossover_fraction = ga.number("crossover_fraction", 0.0, 1.0, 0.8);
  c.ga.generations = static_cast<int>(ga.integer("generations", 1, 100000, 100));
  c.ga.stall_generations = static_cast<int>(ga.integer("stall_generations", 1, 100000, 25));
  c.ga.search_radius_m = ga.number("search_radius_m", 0.1, 1e5, 30.0, "m");
  if (ga.has("z_range_m")) {
    const auto zr = ga.numbers("z_range_m", 2, -1e4, 1e4, "m");
    if (zr[0] >= zr[1]) throw config::ConfigError(ga.where("z_range_m") + ": must be [low, high]");
    c.ga.z_lo_m = zr[0];
    c.ga.z_hi_m = zr[1];
  }
  c.ga.fitness_cov_scale = ga.number("fitness_cov_scale", 1e-6, 1e6, 1.0);
  c.ga.sigma_floor_m = ga.number("sigma_floor_m", 1e-4, 100.0, 0.05, "m");
  u.check_unknown();
  return c;
}

}  // namespace nr5g::ue_receiver
