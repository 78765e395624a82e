// Shared test helper: a cost function's Jacobians against numeric ones, both
// in the tangent space of each parameter block's manifold, with Ceres'
// GradientChecker doing the differencing and the mapping (Ceres' numeric
// diff, central differences, `relative_step_size` h; nullptr manifold:
// Euclidean block).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <ceres/cost_function.h>
#include <ceres/gradient_checker.h>
#include <ceres/manifold.h>
#include <ceres/numeric_diff_options.h>

namespace nr5g::test {

/// Max |J_analytic - J_numeric| / max(1, |J_numeric|) over all entries of
/// the tangent-space Jacobians (an absolute error for entries below 1, so
/// structural zeros with difference noise do not count as relative errors).
/// Infinity when the cost function fails to evaluate.
inline double jacobian_error(const ceres::CostFunction& f, const std::vector<double*>& x,
                             const std::vector<const ceres::Manifold*>& manifolds, double h = 1e-6) {
  ceres::NumericDiffOptions options;
  options.relative_step_size = h;
  const ceres::GradientChecker checker(&f, &manifolds, options);
  ceres::GradientChecker::ProbeResults results;
  checker.Probe(x.data(), std::numeric_limits<double>::infinity(), &results);
  if (!results.return_value) return std::numeric_limits<double>::infinity();
  double worst = 0.0;
  for (std::size_t k = 0; k < results.local_jacobians.size(); ++k) {
    const auto& a = results.local_jacobians[k];
    const auto& n = results.local_numeric_jacobians[k];
    for (int i = 0; i < a.rows(); ++i)
      for (int j = 0; j < a.cols(); ++j)
        worst = std::max(worst, std::fabs(a(i, j) - n(i, j)) / std::max(1.0, std::fabs(n(i, j))));
  }
  return worst;
}

}  // namespace nr5g::test
