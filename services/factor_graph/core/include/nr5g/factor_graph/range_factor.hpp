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

/// The NLoS mixture of one range (docs/estimation.md, "NLoS mixture"): with
/// e = |…| + c − range (metres) and s the receiver's NLoS score, the range's
/// error is LoS, N(0, σ²), with weight 1 − s, or NLoS, e ~ N(−μ, σ_N²) (a
/// late first path: the range is long by about μ), with weight s. A
/// max-mixture: at each evaluation the component with the larger weighted
/// likelihood is taken, its whitened residual first and, second, the
/// constant sqrt(2·(ℓ_max − ℓ_k)), ℓ_k = log(w_k/σ_k), so the cost is that
/// component's negative log-likelihood (up to one constant per factor).
/// Same parameter blocks as RangeFactor; no robust loss on top.
class NlosMixtureRangeFactor final : public ceres::CostFunction {
 public:
  NlosMixtureRangeFactor(const nav::RangeMeasurement& m, const Eigen::Vector3d& p_AinB, bool tdoa, double score,
                         double excess_mean_m, double excess_sigma_m);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  /// Which component the last evaluation at `parameters` takes (true: NLoS).
  bool nlos_at(double const* const* parameters) const;

 private:
  RangeFactor range_;
  double sigma_m_, mean_m_, sigma_n_m_;
  double log_w_los_, log_w_nlos_;  // log(w/σ) of each component
};

}  // namespace nr5g::factor_graph
