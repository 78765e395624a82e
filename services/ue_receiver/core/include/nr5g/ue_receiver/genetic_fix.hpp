// The paper's genetic-algorithm multilateration (`paper`, §3.2): a 3D
// position population, fitness Σ_i (‖p − s_i‖ − ρ_i)², x and y taken from the
// best 3D individual. The paper defers the setup to its ref. [16]; we follow
// MATLAB's `ga` defaults (which [16] used through the 5G toolbox workflow)
// where the paper is silent, and its BEB numbers (population 200, elite 5 %):
//   population 200, elite ceil(0.05·200) = 10, tournament selection (size 2),
//   crossover fraction 0.8 (intermediate/heuristic blend), Gaussian mutation
//   whose scale shrinks linearly to 0 over the generations, at most 100
//   generations, stop after 25 generations without improvement > 1e-10 m².
// The GA itself is nr5g::opt::minimize_genetic (nr5g/common/genetic.hpp).
// Covariance: the paper scales the fitness into a covariance with an
// experimental factor; we use σ̂² = fitness/(n − 3) (floored) times the 2D
// geometry (Σ [cos θ_i, sin θ_i]ᵀ[cos θ_i, sin θ_i])⁻¹, θ_i = atan2 of the
// gNB bearing, times `fitness_cov_scale`; z gets a fixed large variance.
#pragma once

#include <cstdint>
#include <random>

#include "nr5g/ue_receiver/position_fix.hpp"

namespace nr5g::ue_receiver {

struct GeneticConfig {
  int population = 200;
  double elite_fraction = 0.05;
  double crossover_fraction = 0.8;
  int generations = 100;
  int stall_generations = 25;
  double tolerance_m2 = 1e-10;
  double search_radius_m = 30.0;  // xy box half-size around the centre (last fix)
  double z_lo_m = -10.0, z_hi_m = 30.0;
  double fitness_cov_scale = 1.0;
  double sigma_floor_m = 0.05;   // floor of σ̂ for the fitness-scaled covariance
  double z_variance_m2 = 100.0;  // z excluded, as in the paper
};

MlatSolution solve_genetic(const std::vector<RangeMeasurement>& ranges, const GeneticConfig& cfg,
                           const Eigen::Vector3d& p_center, std::mt19937_64& rng);

}  // namespace nr5g::ue_receiver
