// Marginalisation: on a linear-Gaussian chain the fixed-lag solution with its
// Schur-complement prior equals the full batch solution (mean and covariance).
#include <memory>
#include <vector>

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include "nr5g/factor_graph/marginalizer.hpp"

namespace nr5g {
namespace {

using factor_graph::BlockLayout;
using factor_graph::FactorRef;
using factor_graph::PriorBlock;

// r = (x_j - x_i - u) / s  (2D)
struct Between {
  Eigen::Vector2d u;
  double s;
  template <typename T>
  bool operator()(const T* a, const T* b, T* r) const {
    for (int k = 0; k < 2; ++k) r[k] = (b[k] - a[k] - T(u[k])) / T(s);
    return true;
  }
};
// r = (x - z) / s
struct Unary {
  Eigen::Vector2d z;
  double s;
  template <typename T>
  bool operator()(const T* a, T* r) const {
    for (int k = 0; k < 2; ++k) r[k] = (a[k] - T(z[k])) / T(s);
    return true;
  }
};

struct Chain {
  static constexpr int N = 8;
  double x[N][2] = {};
  std::vector<std::vector<std::pair<ceres::CostFunction*, std::vector<int>>>> by_lowest;
  Chain() {
    by_lowest.resize(N);
    by_lowest[0].push_back({new ceres::AutoDiffCostFunction<Unary, 2, 2>(new Unary{{0, 0}, 0.1}), {0}});
    for (int k = 0; k + 1 < N; ++k)
      by_lowest[k].push_back(
          {new ceres::AutoDiffCostFunction<Between, 2, 2, 2>(new Between{{1.0, 0.1 * k}, 0.05}), {k, k + 1}});
    for (int k = 1; k < N; k += 2)
      by_lowest[k].push_back(
          {new ceres::AutoDiffCostFunction<Unary, 2, 2>(new Unary{{1.02 * k, 0.3 + 0.01 * k * k}, 0.2}), {k}});
  }
  ~Chain() {
    for (auto& v : by_lowest)
      for (auto& f : v) delete f.first;
  }
};

Eigen::MatrixXd solve_and_cov_last(ceres::Problem& p, double* last) {
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.function_tolerance = 1e-16;
  o.gradient_tolerance = 1e-16;
  o.parameter_tolerance = 1e-16;
  ceres::Solver::Summary s;
  ceres::Solve(o, &p, &s);
  ceres::Covariance::Options co;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> blocks{{last, last}};
  EXPECT_TRUE(cov.Compute(blocks, &p));
  Eigen::Matrix2d C;
  cov.GetCovarianceBlock(last, last, C.data());
  return C;
}

TEST(Marginalization, WindowedSolutionEqualsBatchOnLinearGaussianChain) {
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  // batch
  Chain batch;
  ceres::Problem pb(po);
  for (int k = 0; k < Chain::N; ++k)
    for (auto& f : batch.by_lowest[k]) {
      std::vector<double*> bl;
      for (int i : f.second) bl.push_back(batch.x[i]);
      pb.AddResidualBlock(f.first, nullptr, bl);
    }
  const Eigen::MatrixXd Cb = solve_and_cov_last(pb, batch.x[Chain::N - 1]);

  // windowed: marginalise x0..x(M-1) one at a time (each at an arbitrary
  // linearisation point: linear factors make it exact), then solve the rest
  Chain win;
  for (int k = 0; k < Chain::N; ++k) win.x[k][0] = 0.37 * k, win.x[k][1] = -0.2;
  const int M = 4;
  std::vector<std::unique_ptr<factor_graph::LinearPrior>> priors;
  for (int k = 0; k < M; ++k) {
    std::vector<FactorRef> refs;
    for (auto& f : win.by_lowest[k]) {
      FactorRef r;
      r.cost = f.first;
      for (int i : f.second) r.blocks.push_back(win.x[i]);
      refs.push_back(r);
    }
    if (!priors.empty()) refs.push_back(FactorRef{priors.back().get(), nullptr, {win.x[k]}});
    BlockLayout marg, keep;
    marg.add(PriorBlock{win.x[k], false, 2});
    keep.add(PriorBlock{win.x[k + 1], false, 2});
    priors.push_back(factor_graph::marginalize(refs, marg, keep));
  }
  ceres::Problem pw(po);
  pw.AddResidualBlock(priors.back().get(), nullptr, win.x[M]);
  for (int k = M; k < Chain::N; ++k)
    for (auto& f : win.by_lowest[k]) {
      std::vector<double*> bl;
      for (int i : f.second) bl.push_back(win.x[i]);
      pw.AddResidualBlock(f.first, nullptr, bl);
    }
  const Eigen::MatrixXd Cw = solve_and_cov_last(pw, win.x[Chain::N - 1]);
  for (int k = M; k < Chain::N; ++k)
    for (int d = 0; d < 2; ++d) EXPECT_NEAR(win.x[k][d], batch.x[k][d], 1e-7) << k;
  EXPECT_LT((Cw - Cb).norm(), 1e-7 * Cb.norm());
}

}  // namespace
}  // namespace nr5g
