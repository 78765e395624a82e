#include "nr5g/ue_receiver/genetic_fix.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Dense>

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

PositionFix solve_genetic(const std::vector<RangeMeasurement>& ranges, const GeneticConfig& cfg,
                          const Eigen::Vector3d& p_center, std::mt19937_64& rng) {
  PositionFix fix;
  if (ranges.size() < 3 || cfg.population < 4) return fix;
  const std::size_t pop = static_cast<std::size_t>(cfg.population);
  const std::size_t n_elite = std::min(
      pop - 1, static_cast<std::size_t>(std::ceil(cfg.elite_fraction * static_cast<double>(pop))));
  const std::size_t n_rest = pop - n_elite;
  const std::size_t n_cross = static_cast<std::size_t>(
      std::round(cfg.crossover_fraction * static_cast<double>(n_rest)));

  const Eigen::Vector3d lo(p_center.x() - cfg.search_radius_m, p_center.y() - cfg.search_radius_m,
                           cfg.z_lo_m);
  const Eigen::Vector3d hi(p_center.x() + cfg.search_radius_m, p_center.y() + cfg.search_radius_m,
                           cfg.z_hi_m);
  const Eigen::Vector3d span = hi - lo;
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_int_distribution<std::size_t> pick(0, pop - 1);

  std::vector<Eigen::Vector3d> x(pop), next(pop);
  std::vector<double> f(pop);
  std::vector<std::size_t> order(pop);
  for (auto& v : x) v = lo + span.cwiseProduct(Eigen::Vector3d(u01(rng), u01(rng), u01(rng)));

  auto clamp_box = [&](Eigen::Vector3d v) { return v.cwiseMax(lo).cwiseMin(hi); };
  auto tournament = [&]() {
    const std::size_t a = pick(rng), c = pick(rng);
    return f[a] <= f[c] ? a : c;
  };

  double best = std::numeric_limits<double>::infinity();
  int stall = 0, gen = 0;
  for (; gen < cfg.generations; ++gen) {
    for (std::size_t i = 0; i < pop; ++i) f[i] = fitness(x[i], ranges);
    std::iota(order.begin(), order.end(), 0);
    std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n_elite),
                      order.end(), [&](std::size_t a, std::size_t c) { return f[a] < f[c]; });
    const double gen_best = f[order[0]];
    if (best - gen_best > cfg.tolerance_m2) {
      stall = 0;
    } else if (++stall >= cfg.stall_generations) {
      break;
    }
    best = std::min(best, gen_best);

    // Elites survive unchanged; crossover children blend two tournament
    // winners (intermediate crossover, ratio in [−0.25, 1.25] per axis);
    // the rest are Gaussian mutants whose scale shrinks to 0 (MATLAB's
    // mutationgaussian with Shrink = 1).
    const double shrink = 1.0 - static_cast<double>(gen) / static_cast<double>(cfg.generations);
    std::size_t k = 0;
    for (; k < n_elite; ++k) next[k] = x[order[k]];
    for (std::size_t c = 0; c < n_cross; ++c, ++k) {
      const Eigen::Vector3d& a = x[tournament()];
      const Eigen::Vector3d& b = x[tournament()];
      Eigen::Vector3d child;
      for (int d = 0; d < 3; ++d) child(d) = a(d) + (-0.25 + 1.5 * u01(rng)) * (b(d) - a(d));
      next[k] = clamp_box(child);
    }
    for (; k < pop; ++k) {
      Eigen::Vector3d m = x[tournament()];
      for (int d = 0; d < 3; ++d) m(d) += 0.5 * shrink * span(d) * n01(rng);
      next[k] = clamp_box(m);
    }
    std::swap(x, next);
  }
  for (std::size_t i = 0; i < pop; ++i) f[i] = fitness(x[i], ranges);
  const std::size_t ib =
      static_cast<std::size_t>(std::min_element(f.begin(), f.end()) - f.begin());

  fix.p_UinW = x[ib];
  fix.cost = f[ib];
  fix.iterations = gen;
  fix.n_used = ranges.size();
  // Fitness-scaled covariance (see header).
  const double dof = std::max(1.0, static_cast<double>(ranges.size()) - 3.0);
  const double s2 = std::max(f[ib] / dof, cfg.sigma_floor_m * cfg.sigma_floor_m);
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
