// The one multilateration of the project (the estimation kernel): robust
// nonlinear least squares with Ceres. ue_receiver's `default` fix and the
// smoother's start-up both use it; the paper's genetic solver
// (ue_receiver/genetic_fix.hpp) returns the same MlatSolution.
//
//   r_i = (‖p − s_i‖ + b − ρ_i) / σ_i      (b = 0 and fixed in ToA mode)
//   r_z = (p_z − z_prior) / σ_z            (z constraint: all gNBs at 25 m and
//                                           the UE at 1 m leave z nearly
//                                           unobservable, VDOP ≈ 20)
// Huber loss on r_i; covariance (JᵀJ)⁻¹ at the solution from the analytic
// Jacobian (u_i/σ_i, 1/σ_i; e_z/σ_z).
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "nr5g/nav/measurements.hpp"

namespace nr5g::nav {

enum class RangeModel {
  Toa,   // ranges absolute: the paper's synchronised network and UE
  Tdoa,  // common unknown UE clock bias b (metres) solved with the position
};

/// A multilateration's answer (not yet a PositionFix: no stamp, no fix point).
struct MlatSolution {
  bool ok = false;
  Eigen::Vector3d p_UinW = Eigen::Vector3d::Zero();  // UE antenna position
  Eigen::Matrix3d cov_p_m2 = Eigen::Matrix3d::Identity();
  double clock_bias_m = 0.0;       // TDoA only
  double clock_bias_var_m2 = 0.0;  // TDoA only
  double cost = 0.0;               // final cost (LS: ½Σ(ρ(r/σ)²); GA: fitness Σ r²)
  int iterations = 0;              // LS iterations or GA generations
  std::size_t n_used = 0;
};

struct LeastSquaresConfig {
  RangeModel model = RangeModel::Toa;
  double z_prior_sigma_m = 0.1;  // <= 0: z free (the bound then shows VDOP)
  double huber_k = 0.0;          // Huber threshold in σ units; <= 0: plain squares (default)
  int max_iterations = 20;
};

/// Needs >= 3 measurements (>= 4 for TDoA with z free). `p_init` is the
/// starting point (last fix or a stated start); `z_prior_m` the z constraint.
MlatSolution solve_least_squares(const std::vector<RangeMeasurement>& ranges, const LeastSquaresConfig& cfg,
                                 const Eigen::Vector3d& p_init, double z_prior_m);

}  // namespace nr5g::nav
