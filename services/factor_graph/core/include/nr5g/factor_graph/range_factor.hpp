// Tight range factor to one gNB (default profile): the signed residual
//   r = (|p_B + R_BtoW p_AinB - p_GinW| + c - range) / sigma
// (c: the epoch's clock bias in metres, TDoA mode only), analytic Jacobians.
// Used under a robust loss (Huber/Cauchy) chosen by the smoother.
// Parameter blocks: q(4) p(3) [c(1) when tdoa].
#pragma once

#include <ceres/cost_function.h>
#include <Eigen/Core>

#include "nr5g/nav/measurements.hpp"

namespace nr5g::factor_graph {

class RangeFactor final : public ceres::CostFunction {
 public:
  RangeFactor(const nav::RangeMeasurement& m, const Eigen::Vector3d& p_AinB, bool tdoa);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  Eigen::Vector3d p_GinW_, p_AinB_;
  double range_m_, inv_sigma_;
  bool tdoa_;
};

}  // namespace nr5g::factor_graph
