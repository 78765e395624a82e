// Linearisation of factors in the tangent space and marginalisation by the
// Schur complement (docs/estimation.md, "Marginalisation"). Ceres has no
// marginalisation API; this follows VINS-Fusion (dense Schur complement,
// eigenvalue-thresholded inverse, prior r0 + J (x (-) x0)) with fuse's
// robust-loss handling (residual and Jacobian scaled by sqrt(rho'), IRLS).
#pragma once

#include <memory>
#include <unordered_map>
#include <vector>

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>
#include <Eigen/Core>

#include "nr5g/factor_graph/linear_prior.hpp"

namespace nr5g::factor_graph {

/// A factor as the linearisation sees it (pointers owned elsewhere).
struct FactorRef {
  const ceres::CostFunction* cost = nullptr;
  const ceres::LossFunction* loss = nullptr;  ///< may be null
  std::vector<double*> blocks;
};

/// Parameter blocks stacked in tangent space.
class BlockLayout {
 public:
  void add(const PriorBlock& b);
  bool contains(const double* p) const { return offset_.count(p) != 0; }
  int offset(const double* p) const { return offset_.at(p); }
  bool is_rotation(const double* p) const { return rotation_.at(p); }
  int dim() const { return dim_; }
  const std::vector<PriorBlock>& blocks() const { return blocks_; }

 private:
  std::vector<PriorBlock> blocks_;
  std::unordered_map<const double*, int> offset_;
  std::unordered_map<const double*, bool> rotation_;
  int dim_ = 0;
};

/// Gauss-Newton system of 1/2 sum |r|^2 at the blocks' current values:
/// H = J^T J, g = J^T r over `layout`; blocks outside it are held constant.
void linearize(const std::vector<FactorRef>& factors, const BlockLayout& layout, Eigen::MatrixXd& H,
               Eigen::VectorXd& g);

/// Marginalises the blocks of `marg` out of `factors` (which may also touch
/// the blocks of `keep`, and nothing else); returns the prior on `keep`
/// linearised at their current values. Eigenvalues below eps * max are
/// dropped (the gauge or unobserved directions stay unconstrained).
std::unique_ptr<LinearPrior> marginalize(const std::vector<FactorRef>& factors, const BlockLayout& marg,
                                         const BlockLayout& keep, double eps = 1e-10);

/// The prior r = J (x (-) x0) with J^T J = inverse(cov) on `blocks`.
std::unique_ptr<LinearPrior> prior_from_covariance(const std::vector<PriorBlock>& blocks, const Eigen::MatrixXd& cov);

}  // namespace nr5g::factor_graph
