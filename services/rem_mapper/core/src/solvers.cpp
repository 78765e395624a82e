// RSSI positioning on the REM (paper sec. 3.4): the paper's GA and the
// default discrete-posterior solver. Maths: docs/rem_mapper.md ("RSSI positioning").
#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "nr5g/common/genetic.hpp"
#include "nr5g/rem_mapper/rem_mapper.hpp"

namespace nr5g::rem_mapper {
namespace {

std::vector<RssiSample> usable(const RadioMap& map, const std::vector<RssiSample>& rss) {
  std::vector<RssiSample> out;
  for (const RssiSample& s : rss)
    if (map.check(s.gnb_id, s.rssi_dbm) == Reject::None) out.push_back(s);
  return out;
}

double rms_misfit(const RadioMap& map, const std::vector<RssiSample>& rss, double x, double y) {
  double s = 0.0;
  for (const RssiSample& r : rss) {
    const double e = r.rssi_dbm - map.predict_dbm(r.gnb_id, x, y);
    s += e * e;
  }
  return std::sqrt(s / static_cast<double>(rss.size()));
}

}  // namespace

Solution2d solve_disc(const RadioMap& map, const std::vector<RssiSample>& rss_in, const Eigen::Vector2d& centre,
                      const RemConfig& cfg) {
  Solution2d sol;
  const std::vector<RssiSample> rss = usable(map, rss_in);
  sol.n_gnbs = static_cast<uint32_t>(rss.size());
  if (rss.size() < std::max<uint32_t>(1, cfg.min_gnbs) || !centre.allFinite()) return sol;
  const double n2 = cfg.rssi_sigma_db * cfg.rssi_sigma_db;
  const double R = cfg.search_radius_m, h = cfg.grid_step_m;
  const int n = static_cast<int>(std::floor(R / h));
  // log-likelihood of every disc point: Gaussian per gNB with variance
  // sigma_meas^2 + var_cell (the REM's own uncertainty), uniform prior.
  std::vector<Eigen::Vector3d> pts;  // x, y, log L
  pts.reserve(static_cast<std::size_t>((2 * n + 1) * (2 * n + 1)));
  double lmax = -std::numeric_limits<double>::infinity();
  for (int j = -n; j <= n; ++j)
    for (int i = -n; i <= n; ++i) {
      const double dx = i * h, dy = j * h;
      if (dx * dx + dy * dy > R * R) continue;
      const double x = centre.x() + dx, y = centre.y() + dy;
      double ll = 0.0;
      for (const RssiSample& r : rss) {
        double var = 0.0;
        const double e = r.rssi_dbm - map.predict_dbm(r.gnb_id, x, y, &var);
        const double s2 = n2 + var;
        ll -= 0.5 * (e * e / s2 + std::log(s2));
      }
      lmax = std::max(lmax, ll);
      pts.emplace_back(x, y, ll);
    }
  double sw = 0.0;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (Eigen::Vector3d& p : pts) {
    p.z() = std::exp(p.z() - lmax);
    sw += p.z();
    mean += p.z() * p.head<2>();
  }
  if (!(sw > 0.0) || !std::isfinite(sw)) return sol;
  mean /= sw;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector3d& p : pts) {
    const Eigen::Vector2d d = p.head<2>() - mean;
    cov += p.z() * d * d.transpose();
  }
  cov /= sw;
  cov += Eigen::Matrix2d::Identity() * (h * h / 12.0);  // the grid's quantisation
  sol.p_AinW = mean;
  sol.cov = cov;
  sol.fitness_db = rms_misfit(map, rss, mean.x(), mean.y());
  sol.ok = mean.allFinite() && cov.allFinite();
  return sol;
}

Solution2d solve_ga(const RadioMap& map, const std::vector<RssiSample>& rss_in, const Eigen::Vector2d& centre,
                    const RemConfig& cfg, std::mt19937_64& rng) {
  Solution2d sol;
  const std::vector<RssiSample> rss = usable(map, rss_in);
  sol.n_gnbs = static_cast<uint32_t>(rss.size());
  if (rss.size() < std::max<uint32_t>(1, cfg.min_gnbs) || !centre.allFinite()) return sol;
  const double R = cfg.search_radius_m;
  opt::GeneticParams p;
  p.population = static_cast<int>(cfg.ga_population);
  p.elite_fraction = cfg.ga_elite_fraction;
  p.crossover_fraction = cfg.ga_crossover_fraction;
  p.generations = static_cast<int>(cfg.ga_generations);
  p.stall_generations = p.generations;  // the paper runs a fixed number of iterations
  p.tolerance = 0.0;
  // Disc constraint: the box [c - R, c + R]^2, then a radial projection of
  // points outside the disc onto its edge.
  auto project = [&](const Eigen::Vector2d& v) -> Eigen::Vector2d {
    const Eigen::Vector2d d = v - centre;
    const double r = d.norm();
    return r > R ? Eigen::Vector2d(centre + d * (R / r)) : v;
  };
  const opt::GeneticResult<2> best = opt::minimize_genetic<2>(
      [&](const Eigen::Vector2d& x) { return rms_misfit(map, rss, x.x(), x.y()); }, Eigen::Vector2d(centre.array() - R),
      Eigen::Vector2d(centre.array() + R), p, rng, project);
  if (!best.ok) return sol;
  // Covariance: the REM's Fisher information at the solution (numerical
  // gradients, weights 1/(sigma^2 + var_cell)) plus the disc as a prior of
  // R^2/4 per axis (the variance of a uniform disc).
  const double n2 = cfg.rssi_sigma_db * cfg.rssi_sigma_db;
  const double hd = std::max(0.05, 0.5 * std::min(cfg.grid_step_m, map.grid().resolution_m));
  Eigen::Matrix2d info = Eigen::Matrix2d::Identity() * (4.0 / (R * R));
  for (const RssiSample& r : rss) {
    double var = 0.0;
    map.predict_dbm(r.gnb_id, best.x.x(), best.x.y(), &var);
    const Eigen::Vector2d g((map.predict_dbm(r.gnb_id, best.x.x() + hd, best.x.y()) -
                             map.predict_dbm(r.gnb_id, best.x.x() - hd, best.x.y())) /
                                (2 * hd),
                            (map.predict_dbm(r.gnb_id, best.x.x(), best.x.y() + hd) -
                             map.predict_dbm(r.gnb_id, best.x.x(), best.x.y() - hd)) /
                                (2 * hd));
    info += g * g.transpose() / (n2 + var);
  }
  sol.p_AinW = best.x;
  sol.cov = info.inverse();
  sol.fitness_db = best.fitness;
  sol.ok = sol.p_AinW.allFinite() && sol.cov.allFinite();
  return sol;
}

}  // namespace nr5g::rem_mapper
