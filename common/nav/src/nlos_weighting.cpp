#include "nr5g/nav/nlos_weighting.hpp"

#include <algorithm>
#include <cmath>

namespace nr5g::nav {

NlosWeighting parse_nlos_weighting(const config::Node& n, const NlosWeighting& defaults) {
  NlosWeighting w = defaults;
  w.enabled = n.flag("enabled", w.enabled);
  w.excess_mean_m = n.number("excess_mean_m", 0.0, 1e4, w.excess_mean_m, "m");
  w.excess_sigma_m = n.number("excess_sigma_m", 0.0, 1e4, w.excess_sigma_m, "m");
  n.check_unknown();
  return w;
}

RangeMeasurement nlos_weighted(const RangeMeasurement& m, const NlosWeighting& w) {
  if (!w.enabled || !std::isfinite(m.nlos_score)) return m;
  const double s = std::clamp(m.nlos_score, 0.0, 1.0);
  const double mu = w.excess_mean_m, sn = w.excess_sigma_m;
  RangeMeasurement out = m;
  out.range_m = m.range_m - s * mu;
  out.sigma_m = std::sqrt(m.sigma_m * m.sigma_m + s * sn * sn + s * (1.0 - s) * mu * mu);
  return out;
}

MlatSolution solve_nlos_weighted(const std::vector<RangeMeasurement>& ranges, const NlosWeighting& w,
                                 const LeastSquaresConfig& cfg, const Eigen::Vector3d& p_init, double z_prior_m) {
  std::vector<RangeMeasurement> weighted;
  weighted.reserve(ranges.size());
  for (const RangeMeasurement& m : ranges) weighted.push_back(nlos_weighted(m, w));
  return solve_least_squares(weighted, cfg, p_init, z_prior_m);
}

}  // namespace nr5g::nav
