// Chi-square quantiles for Mahalanobis gating and consistency bands.
#pragma once

namespace nr5g::nav {

/// P(X <= x) for X ~ chi^2(dof) (regularised lower incomplete gamma).
double chi2_cdf(double x, double dof);
/// x with chi2_cdf(x, dof) = p, p in (0, 1) (bisection on the cdf; ~1e-10 rel.).
double chi2_quantile(double p, double dof);

/// The two-sided 95 % band of an averaged NEES per dof (ANEES) over `dof`
/// independent chi^2 degrees of freedom: chi^2 quantiles 0.025, 0.975 / dof.
struct AneesBand {
  double lo, hi;
};
AneesBand anees_band_95(double dof);

}  // namespace nr5g::nav
