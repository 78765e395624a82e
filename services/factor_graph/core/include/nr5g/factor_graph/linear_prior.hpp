// Prior factor (paper sec. 3.3.1) and marginalisation prior in one form:
//   r = r0 + J (x (-) x0),
// x (-) x0 the manifold Minus per block (Log(q0^-1 q) for a rotation,
// x - x0 for a vector), stacked in tangent space. The start-up prior has
// r0 = 0 and J the inverse Cholesky factor of the initial covariance; the
// marginalisation prior has J, r0 from the Schur complement (marginalizer.hpp).
#pragma once

#include <vector>

#include <ceres/cost_function.h>
#include <Eigen/Core>

namespace nr5g::factor_graph {

struct PriorBlock {
  double* ptr = nullptr;  ///< the parameter block it constrains
  bool rotation = false;  ///< quaternion (ambient 4, tangent 3) or vector
  int size = 0;           ///< ambient size
  int tangent_size() const { return rotation ? 3 : size; }
};

class LinearPrior final : public ceres::CostFunction {
 public:
  /// x0 taken from the blocks' current values.
  LinearPrior(std::vector<PriorBlock> blocks, Eigen::MatrixXd J, Eigen::VectorXd r0);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  const std::vector<PriorBlock>& blocks() const { return blocks_; }
  std::vector<double*> parameter_pointers() const;

 private:
  std::vector<PriorBlock> blocks_;
  std::vector<Eigen::VectorXd> x0_;
  Eigen::MatrixXd J_;
  Eigen::VectorXd r0_;
};

}  // namespace nr5g::factor_graph
