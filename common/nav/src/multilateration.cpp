#include "nr5g/nav/multilateration.hpp"

#include <cmath>

#include <ceres/ceres.h>
#include <Eigen/Dense>

namespace nr5g::nav {
namespace {

// One range (or pseudorange) residual; autodiff is cheap at 4 parameters.
struct RangeResidual {
  RangeResidual(const Eigen::Vector3d& s, double rho, double inv_sigma) : s_(s), rho_(rho), inv_sigma_(inv_sigma) {}
  template <typename T>
  bool operator()(const T* p, const T* b, T* r) const {
    const T dx = p[0] - T(s_.x()), dy = p[1] - T(s_.y()), dz = p[2] - T(s_.z());
    r[0] = (ceres::sqrt(dx * dx + dy * dy + dz * dz) + b[0] - T(rho_)) * T(inv_sigma_);
    return true;
  }
  Eigen::Vector3d s_;
  double rho_, inv_sigma_;
};

struct ZPriorResidual {
  ZPriorResidual(double z, double inv_sigma) : z_(z), inv_sigma_(inv_sigma) {}
  template <typename T>
  bool operator()(const T* p, T* r) const {
    r[0] = (p[2] - T(z_)) * T(inv_sigma_);
    return true;
  }
  double z_, inv_sigma_;
};

}  // namespace

MlatSolution solve_least_squares(const std::vector<RangeMeasurement>& ranges, const LeastSquaresConfig& cfg,
                                 const Eigen::Vector3d& p_init, double z_prior_m) {
  MlatSolution fix;
  const bool tdoa = cfg.model == RangeModel::Tdoa;
  const bool z_prior = cfg.z_prior_sigma_m > 0.0;
  const std::size_t unknowns = (tdoa ? 4u : 3u) - (z_prior ? 1u : 0u);
  if (ranges.size() < std::max<std::size_t>(3, unknowns)) return fix;

  double p[3] = {p_init.x(), p_init.y(), z_prior ? z_prior_m : p_init.z()};
  double b[1] = {0.0};
  if (tdoa) {
    for (const RangeMeasurement& m : ranges) b[0] += m.range_m - (Eigen::Vector3d(p[0], p[1], p[2]) - m.p_GinW).norm();
    b[0] /= static_cast<double>(ranges.size());
  }

  ceres::Problem::Options popts;
  popts.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(popts);
  for (const RangeMeasurement& m : ranges) {
    auto* cost = new ceres::AutoDiffCostFunction<RangeResidual, 1, 3, 1>(
        new RangeResidual(m.p_GinW, m.range_m, 1.0 / m.sigma_m));
    ceres::LossFunction* loss = cfg.huber_k > 0.0 ? new ceres::HuberLoss(cfg.huber_k) : nullptr;
    problem.AddResidualBlock(cost, loss, p, b);
  }
  if (z_prior)
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<ZPriorResidual, 1, 3>(new ZPriorResidual(z_prior_m, 1.0 / cfg.z_prior_sigma_m)),
        nullptr, p);
  if (!tdoa) problem.SetParameterBlockConstant(b);

  ceres::Solver::Options opts;
  opts.linear_solver_type = ceres::DENSE_QR;
  opts.max_num_iterations = cfg.max_iterations;
  opts.num_threads = 1;
  opts.logging_type = ceres::SILENT;
  opts.minimizer_progress_to_stdout = false;
  opts.function_tolerance = 1e-12;
  opts.parameter_tolerance = 1e-12;
  ceres::Solver::Summary summary;
  ceres::Solve(opts, &problem, &summary);
  if (!summary.IsSolutionUsable()) return fix;

  fix.p_UinW = Eigen::Vector3d(p[0], p[1], p[2]);
  fix.clock_bias_m = tdoa ? b[0] : 0.0;
  fix.cost = summary.final_cost;
  fix.iterations = static_cast<int>(summary.iterations.size());
  fix.n_used = ranges.size();

  // Covariance (JᵀJ)⁻¹ from the analytic Jacobian of the whitened residuals.
  Eigen::Matrix4d info = Eigen::Matrix4d::Zero();
  for (const RangeMeasurement& m : ranges) {
    Eigen::Vector4d h;
    h.head<3>() = (fix.p_UinW - m.p_GinW).normalized() / m.sigma_m;
    h(3) = 1.0 / m.sigma_m;
    info += h * h.transpose();
  }
  if (z_prior) info(2, 2) += 1.0 / (cfg.z_prior_sigma_m * cfg.z_prior_sigma_m);
  const int n = tdoa ? 4 : 3;
  const Eigen::MatrixXd j = info.topLeftCorner(n, n);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(j);
  if (!lu.isInvertible()) return fix;
  const Eigen::MatrixXd cov = lu.inverse();
  fix.cov_p_m2 = cov.topLeftCorner<3, 3>();
  if (tdoa) fix.clock_bias_var_m2 = cov(3, 3);
  fix.ok = std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
  return fix;
}

}  // namespace nr5g::nav
