#include "nr5g/factor_graph/linear_prior.hpp"

#include <Eigen/Geometry>

#include "nr5g/factor_graph/so3_manifold.hpp"
#include "nr5g/nav/so3.hpp"

namespace nr5g::factor_graph {

namespace so3 = nav::so3;

LinearPrior::LinearPrior(std::vector<PriorBlock> blocks, Eigen::MatrixXd J, Eigen::VectorXd r0)
    : blocks_(std::move(blocks)), J_(std::move(J)), r0_(std::move(r0)) {
  set_num_residuals(static_cast<int>(J_.rows()));
  for (const PriorBlock& b : blocks_) {
    mutable_parameter_block_sizes()->push_back(b.size);
    x0_.push_back(Eigen::Map<const Eigen::VectorXd>(b.ptr, b.size));
  }
}

std::vector<double*> LinearPrior::parameter_pointers() const {
  std::vector<double*> out;
  for (const PriorBlock& b : blocks_) out.push_back(b.ptr);
  return out;
}

bool LinearPrior::Evaluate(double const* const* par, double* residuals, double** jac) const {
  const Eigen::Index n = J_.cols();
  Eigen::VectorXd dx(n);
  Eigen::Index off = 0;
  std::vector<Eigen::Vector3d> rot_dx(blocks_.size());
  for (std::size_t k = 0; k < blocks_.size(); ++k) {
    const PriorBlock& b = blocks_[k];
    if (b.rotation) {
      const Eigen::Map<const Eigen::Quaterniond> q(par[k]);
      const Eigen::Map<const Eigen::Quaterniond> q0(x0_[k].data());
      rot_dx[k] = so3::log_q(q0.conjugate() * q);
      dx.segment<3>(off) = rot_dx[k];
    } else {
      dx.segment(off, b.size) = Eigen::Map<const Eigen::VectorXd>(par[k], b.size) - x0_[k];
    }
    off += b.tangent_size();
  }
  {
    Eigen::Map<Eigen::VectorXd> out_(residuals, J_.rows());
    out_ = r0_ + J_ * dx;
  }
  if (jac == nullptr) return true;
  off = 0;
  for (std::size_t k = 0; k < blocks_.size(); ++k) {
    const PriorBlock& b = blocks_[k];
    const int ts = b.tangent_size();
    if (jac[k] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> Jk(jac[k], J_.rows(), b.size);
      if (b.rotation) {
        // d Log(q0^-1 q Exp(e)) / de = Jr^-1(dx)
        const Eigen::Map<const Eigen::Quaterniond> q(par[k]);
        const Eigen::MatrixXd Jt = J_.middleCols(off, 3) * so3::jr_inv(rot_dx[k]);
        Jk = 4.0 * Jt * quaternion_plus_jacobian(Eigen::Quaterniond(q)).transpose();
      } else {
        Jk = J_.middleCols(off, ts);
      }
    }
    off += ts;
  }
  return true;
}

}  // namespace nr5g::factor_graph
