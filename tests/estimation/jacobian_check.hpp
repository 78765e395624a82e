// Shared test helper (fuse-style): a cost function's Jacobians, mapped to the
// tangent space through the blocks' manifolds, against central differences
// of the residual along Plus(x, +-h e_k).
#pragma once

#include <vector>

#include <ceres/cost_function.h>
#include <Eigen/Core>

#include "nr5g/factor_graph/so3_manifold.hpp"

namespace nr5g::test {

/// Max |J_analytic - J_numeric| / max(1, |J_numeric|) over all entries.
inline double jacobian_error(const ceres::CostFunction& f, const std::vector<double*>& x,
                             const std::vector<bool>& rotation, double h = 1e-6) {
  using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const int m = f.num_residuals();
  const auto& sizes = f.parameter_block_sizes();
  std::vector<RowMat> J(sizes.size());
  std::vector<double*> jp(sizes.size());
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    J[k].resize(m, sizes[k]);
    jp[k] = J[k].data();
  }
  Eigen::VectorXd r0(m);
  f.Evaluate(x.data(), r0.data(), jp.data());
  factor_graph::So3Manifold so3;
  double worst = 0.0;
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    const int n = rotation[k] ? 3 : sizes[k];
    Eigen::MatrixXd Ja;
    if (rotation[k]) {
      Eigen::Matrix<double, 4, 3, Eigen::RowMajor> P;
      so3.PlusJacobian(x[k], P.data());
      Ja = J[k] * P;
    } else {
      Ja = J[k];
    }
    const std::vector<double> orig(x[k], x[k] + sizes[k]);
    for (int d = 0; d < n; ++d) {
      Eigen::VectorXd rp(m), rm(m);
      for (int s = -1; s <= 1; s += 2) {
        if (rotation[k]) {
          Eigen::Vector3d delta = Eigen::Vector3d::Zero();
          delta[d] = s * h;
          so3.Plus(orig.data(), delta.data(), x[k]);
        } else {
          std::copy(orig.begin(), orig.end(), x[k]);
          x[k][d] += s * h;
        }
        f.Evaluate(x.data(), (s < 0 ? rm : rp).data(), nullptr);
      }
      std::copy(orig.begin(), orig.end(), x[k]);
      const Eigen::VectorXd num = (rp - rm) / (2.0 * h);
      for (int i = 0; i < m; ++i)
        worst = std::max(worst, std::fabs(Ja(i, d) - num[i]) / std::max(1.0, std::fabs(num[i])));
    }
  }
  return worst;
}

}  // namespace nr5g::test
