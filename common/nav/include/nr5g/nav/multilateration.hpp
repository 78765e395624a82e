// Robust nonlinear least-squares multilateration with Ceres (`default`).
//
//   r_i = (‖p − s_i‖ + b − ρ_i) / σ_i      (b = 0 and fixed in ToA mode)
//   r_z = (p_z − z_prior) / σ_z            (z constraint: all gNBs at 25 m and
//                                           the UE at 1 m leave z nearly
//                                           unobservable, VDOP ≈ 20)
// Huber loss on r_i; covariance (JᵀJ)⁻¹ at the solution from the analytic
// Jacobian (u_i/σ_i, 1/σ_i; e_z/σ_z).
#pragma once

#include "nr5g/ue_receiver/position_fix.hpp"

namespace nr5g::ue_receiver {

struct LeastSquaresConfig {
  RangeModel model = RangeModel::Toa;
  double z_prior_sigma_m = 0.1;  // <= 0: z free (the bound then shows VDOP)
  double huber_k = 0.0;          // Huber threshold in σ units; <= 0: plain squares (default)
  int max_iterations = 20;
};

/// Needs >= 3 measurements (>= 4 for TDoA with z free). `p_init` is the
/// starting point (last fix or a stated start); `z_prior_m` the z constraint.
PositionFix solve_least_squares(const std::vector<RangeMeasurement>& ranges,
                                const LeastSquaresConfig& cfg, const Eigen::Vector3d& p_init,
                                double z_prior_m);

}  // namespace nr5g::ue_receiver
