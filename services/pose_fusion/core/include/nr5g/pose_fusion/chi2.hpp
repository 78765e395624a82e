// Chi-square quantiles for Mahalanobis gating and consistency bands.
#pragma once

namespace nr5g::pose_fusion {

/// P(X <= x) for X ~ chi^2(dof) (regularised lower incomplete gamma).
double chi2_cdf(double x, double dof);
/// x with chi2_cdf(x, dof) = p, p in (0, 1) (bisection on the cdf; ~1e-10 rel.).
double chi2_quantile(double p, double dof);

}  // namespace nr5g::pose_fusion
