// IMU preintegration factor between keyframes i and j (Forster et al. 2017,
// VINS-Fusion layout): 15 residuals [r_theta, r_p, r_v, r_bg, r_ba] whitened
// by the preintegrated covariance (which holds the bias random walk), with
// analytic Jacobians (docs/estimation.md, "IMU factor").
// Parameter blocks: q_i(4) p_i(3) v_i(3) b_i(6: b_g, b_a) q_j p_j v_j b_j.
#pragma once

#include <memory>

#include <ceres/sized_cost_function.h>

#include "nr5g/factor_graph/preintegration.hpp"

namespace nr5g::factor_graph {

class ImuFactor final : public ceres::SizedCostFunction<15, 4, 3, 3, 6, 4, 3, 3, 6> {
 public:
  explicit ImuFactor(std::shared_ptr<const Preintegration> pre);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  const Preintegration& preintegration() const { return *pre_; }

 private:
  std::shared_ptr<const Preintegration> pre_;
  Eigen::Matrix<double, 15, 15> sqrt_info_;
};

}  // namespace nr5g::factor_graph
