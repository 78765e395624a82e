// A range with the receiver's NLoS score as one Gaussian (docs/estimation.md,
// "NLoS weighting"). The receiver's score s ∈ [0, 1] is read as the
// probability that the first path is late; the range error is then the
// mixture (1 − s)·N(0, σ²) + s·N(μ_N, σ_N²), μ_N and σ_N the estimator's own
// model of how much longer an NLoS range is (set on tuning drops, never the
// emulator's `channel:`). It enters the estimators moment-matched:
//
//   ρ' = ρ − s·μ_N,   σ'² = σ² + s·σ_N² + s(1 − s)·μ_N²
//
// the mean and variance of the mixture. One Gaussian per range, fixed by the
// evidence: no switching between components, so the cost stays smooth and a
// least-squares covariance stays the covariance (a ranged fix of mostly LoS
// ranges keeps its σ; one of mostly NLoS ranges reports tens of metres).
#pragma once

#include <vector>

#include "nr5g/common/config.hpp"
#include "nr5g/nav/measurements.hpp"
#include "nr5g/nav/multilateration.hpp"

namespace nr5g::nav {

struct NlosWeighting {
  bool enabled = false;
  double excess_mean_m = 15.0;   // μ_N
  double excess_sigma_m = 20.0;  // σ_N
};

/// Reads `enabled`, `excess_mean_m`, `excess_sigma_m` of node `n` (absent
/// keys keep `defaults`); unknown keys are errors.
NlosWeighting parse_nlos_weighting(const config::Node& n, const NlosWeighting& defaults = {});

/// The moment-matched range of the header; unchanged when the weighting is
/// off or the range has no score (NaN).
RangeMeasurement nlos_weighted(const RangeMeasurement& m, const NlosWeighting& w);

/// solve_least_squares on the weighted ranges (the plain solve when off).
MlatSolution solve_nlos_weighted(const std::vector<RangeMeasurement>& ranges, const NlosWeighting& w,
                                 const LeastSquaresConfig& cfg, const Eigen::Vector3d& p_init, double z_prior_m);

}  // namespace nr5g::nav
