// A real-coded genetic algorithm over a box in R^N, shared by the paper's GA
// multilateration (ue_receiver, sec. 3.2) and the BEB's RSSI positioning
// (rem_mapper, sec. 3.4). Header-only: fitness and projection are inlined.
//
// The paper defers the setup to its ref. [16]; we follow MATLAB's `ga`
// defaults where the paper is silent:
//   elite ceil(elite_fraction * population) individuals survive unchanged,
//   tournament selection (size 2), a crossover fraction of the rest made by
//   intermediate crossover (child = a + u (b - a), u in [-0.25, 1.25] per
//   axis), the others Gaussian mutants whose scale 0.5 * span shrinks
//   linearly to 0 over the generations (mutationgaussian, Shrink = 1);
//   stop after `generations`, or after `stall_generations` without an
//   improvement larger than `tolerance`.
// Children are clamped into the box, then passed through `project` (the
// identity by default; rem_mapper projects into its search disc).
//
// RNG draws, in order: the initial population, per individual the axes
// N-1 ... 0 (this reproduces, bit for bit, the fixes the ue_receiver GA gave
// before the refactor, when the three draws were constructor arguments that
// GCC evaluates right to left); per generation the tournaments and the
// crossover / mutation draws in population order.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include <Eigen/Core>

namespace nr5g::opt {

struct GeneticParams {
  int population = 200;
  double elite_fraction = 0.05;
  double crossover_fraction = 0.8;
  int generations = 100;
  int stall_generations = 25;
  double tolerance = 1e-10;  ///< improvement of the best fitness that resets the stall count
};

template <int N>
struct GeneticResult {
  bool ok = false;
  Eigen::Matrix<double, N, 1> x = Eigen::Matrix<double, N, 1>::Zero();
  double fitness = std::numeric_limits<double>::infinity();
  int generations = 0;  ///< generations run
};

struct IdentityProjection {
  template <typename V>
  V operator()(const V& v) const {
    return v;
  }
};

/// Minimises fitness(x) over the box [lo, hi]. Returns ok = false (no RNG
/// draws) when the population is below 4.
template <int N, typename Fitness, typename Project = IdentityProjection>
GeneticResult<N> minimize_genetic(const Fitness& fitness, const Eigen::Matrix<double, N, 1>& lo,
                                  const Eigen::Matrix<double, N, 1>& hi, const GeneticParams& cfg, std::mt19937_64& rng,
                                  const Project& project = Project{}) {
  using Vec = Eigen::Matrix<double, N, 1>;
  GeneticResult<N> out;
  if (cfg.population < 4) return out;
  const std::size_t pop = static_cast<std::size_t>(cfg.population);
  const std::size_t n_elite =
      std::min(pop - 1, static_cast<std::size_t>(std::ceil(cfg.elite_fraction * static_cast<double>(pop))));
  const std::size_t n_rest = pop - n_elite;
  const std::size_t n_cross =
      static_cast<std::size_t>(std::round(cfg.crossover_fraction * static_cast<double>(n_rest)));

  const Vec span = hi - lo;
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_int_distribution<std::size_t> pick(0, pop - 1);

  std::vector<Vec, Eigen::aligned_allocator<Vec>> x(pop), next(pop);
  std::vector<double> f(pop);
  std::vector<std::size_t> order(pop);
  for (Vec& v : x) {
    Vec u;
    for (int d = N - 1; d >= 0; --d) u(d) = u01(rng);
    v = project(Vec(lo + span.cwiseProduct(u)));
  }

  auto clamp_box = [&](const Vec& v) { return project(Vec(v.cwiseMax(lo).cwiseMin(hi))); };
  auto tournament = [&]() {
    const std::size_t a = pick(rng), c = pick(rng);
    return f[a] <= f[c] ? a : c;
  };

  double best = std::numeric_limits<double>::infinity();
  int stall = 0, gen = 0;
  for (; gen < cfg.generations; ++gen) {
    for (std::size_t i = 0; i < pop; ++i) f[i] = fitness(x[i]);
    std::iota(order.begin(), order.end(), 0);
    std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n_elite), order.end(),
                      [&](std::size_t a, std::size_t c) { return f[a] < f[c]; });
    const double gen_best = f[order[0]];
    if (best - gen_best > cfg.tolerance) {
      stall = 0;
    } else if (++stall >= cfg.stall_generations) {
      break;
    }
    best = std::min(best, gen_best);

    const double shrink = 1.0 - static_cast<double>(gen) / static_cast<double>(cfg.generations);
    std::size_t k = 0;
    for (; k < n_elite; ++k) next[k] = x[order[k]];
    for (std::size_t c = 0; c < n_cross; ++c, ++k) {
      const Vec& a = x[tournament()];
      const Vec& b = x[tournament()];
      Vec child;
      for (int d = 0; d < N; ++d) child(d) = a(d) + (-0.25 + 1.5 * u01(rng)) * (b(d) - a(d));
      next[k] = clamp_box(child);
    }
    for (; k < pop; ++k) {
      Vec m = x[tournament()];
      for (int d = 0; d < N; ++d) m(d) += 0.5 * shrink * span(d) * n01(rng);
      next[k] = clamp_box(m);
    }
    std::swap(x, next);
  }
  for (std::size_t i = 0; i < pop; ++i) f[i] = fitness(x[i]);
  const std::size_t ib = static_cast<std::size_t>(std::min_element(f.begin(), f.end()) - f.begin());
  out.x = x[ib];
  out.fitness = f[ib];
  out.generations = gen;
  out.ok = std::isfinite(f[ib]);
  return out;
}

}  // namespace nr5g::opt
