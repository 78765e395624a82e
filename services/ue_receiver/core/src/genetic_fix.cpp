#include "nr5g/ue_receiver/genetic_fix.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "nr5g/common/genetic.hpp"

namespace nr5g::ue_receiver {
namespace {

double fitness(const Eigen::Vector3d& p, const std::vector<RangeMeasurement>& ranges) {
  double f = 0.0;
  for (const RangeMeasurement& m : ranges) {
    const double r = (p - m.p_GinW).norm() - m.range_m;
    f += r * r;
  }
  return f;
}

}  // namespace

MlatSolution solve_genetic(const std::vector<RangeMeasurement>& ranges, const GeneticConfig& cfg,
                           const Eigen::Vector3d& p_center, std::mt19937_64& rng) {
  MlatSolution fix;
  if (ranges.size() < 3 || cfg.population < 4) return fix;
  const Eigen::Vector3d lo(p_center.x() - cfg.search_radius_m, p_center.y() - cfg.search_radius_m, cfg.z_lo_m);
  const Eigen::Vector3d hi(p_center.x() + cfg.search_radius_m, p_center.y() + cfg.search_radius_m, cfg.z_hi_m);
  opt::GeneticParams params;
  params.population = cfg.population;
  params.elite_fraction = cfg.elite_fraction;
  params.crossover_fraction = cfg.crossover_fraction;
  params.generations = cfg.generations;
  params.stall_generations = cfg.stall_generations;
  params.tolerance = cfg.tolerance_m2;
  const opt::GeneticResult<3> best =
      opt::minimize_genetic<3>([&](const Eigen::Vector3d& p) { return fitness(p, ranges); }, lo, hi, params, rng);

  fix.p_UinW = best.x;
  fix.cost = best.fitness;
  fix.iterations = best.generations;
  fix.n_used = ranges.size();
  // Fitness-scaled covariance (see header).
  const double dof = std::max(1.0, static_cast<double>(ranges.size()) - 3.0);
  const double s2 = std::max(best.fitness / dof, cfg.sigma_floor_m * cfg.sigma_floor_m);
  Eigen::Matrix2d g = Eigen::Matrix2d::Zero();
  for (const RangeMeasurement& m : ranges) {
    const double th = std::atan2(fix.p_UinW.y() - m.p_GinW.y(), fix.p_UinW.x() - m.p_GinW.x());
    const Eigen::Vector2d u(std::cos(th), std::sin(th));
    g += u * u.transpose();
  }
  fix.cov_p_m2.setZero();
  fix.cov_p_m2.topLeftCorner<2, 2>() = cfg.fitness_cov_scale * s2 * g.inverse();
  fix.cov_p_m2(2, 2) = cfg.z_variance_m2;
  fix.ok = std::isfinite(fix.p_UinW.x()) && std::isfinite(fix.p_UinW.y());
  return fix;
}

}  // namespace nr5g::ue_receiver
