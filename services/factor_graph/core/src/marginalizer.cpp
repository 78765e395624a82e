#include "nr5g/factor_graph/marginalizer.hpp"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "nr5g/factor_graph/so3_manifold.hpp"

namespace nr5g::factor_graph {

void BlockLayout::add(const PriorBlock& b) {
  if (contains(b.ptr)) return;
  blocks_.push_back(b);
  offset_[b.ptr] = dim_;
  rotation_[b.ptr] = b.rotation;
  dim_ += b.tangent_size();
}

void linearize(const std::vector<FactorRef>& factors, const BlockLayout& layout, Eigen::MatrixXd& H,
               Eigen::VectorXd& g) {
  const int n = layout.dim();
  H = Eigen::MatrixXd::Zero(n, n);
  g = Eigen::VectorXd::Zero(n);
  using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  for (const FactorRef& f : factors) {
    const int m = f.cost->num_residuals();
    const auto& sizes = f.cost->parameter_block_sizes();
    std::vector<RowMat> J_amb(sizes.size());
    std::vector<double*> jac_ptrs(sizes.size());
    for (std::size_t k = 0; k < sizes.size(); ++k) {
      J_amb[k].resize(m, sizes[k]);
      jac_ptrs[k] = J_amb[k].data();
    }
    Eigen::VectorXd r(m);
    if (!f.cost->Evaluate(f.blocks.data(), r.data(), jac_ptrs.data())) continue;
    // Tangent Jacobian of every block inside the layout; H, g accumulated
    // block by block (a factor touches a few blocks of a wide layout).
    std::vector<std::pair<int, Eigen::MatrixXd>> Jt;
    for (std::size_t k = 0; k < sizes.size(); ++k) {
      if (!layout.contains(f.blocks[k])) continue;
      const int off = layout.offset(f.blocks[k]);
      if (layout.is_rotation(f.blocks[k])) {
        const Eigen::Map<const Eigen::Quaterniond> q(f.blocks[k]);
        Jt.emplace_back(off, J_amb[k] * quaternion_plus_jacobian(Eigen::Quaterniond(q)));
      } else {
        Jt.emplace_back(off, J_amb[k]);
      }
    }
    if (f.loss != nullptr) {
      double rho[3];
      f.loss->Evaluate(r.squaredNorm(), rho);
      const double w = std::sqrt(std::max(rho[1], 0.0));
      r *= w;
      for (auto& b : Jt) b.second *= w;
    }
    for (std::size_t a = 0; a < Jt.size(); ++a) {
      const auto& [oa, Ja] = Jt[a];
      g.segment(oa, Ja.cols()).noalias() += Ja.transpose() * r;
      for (std::size_t b = 0; b < Jt.size(); ++b) {
        const auto& [ob, Jb] = Jt[b];
        H.block(oa, ob, Ja.cols(), Jb.cols()).noalias() += Ja.transpose() * Jb;
      }
    }
  }
}

std::unique_ptr<LinearPrior> marginalize(const std::vector<FactorRef>& factors, const BlockLayout& marg,
                                         const BlockLayout& keep, double eps) {
  BlockLayout all;
  for (const PriorBlock& b : marg.blocks()) all.add(b);
  for (const PriorBlock& b : keep.blocks()) all.add(b);
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  linearize(factors, all, H, g);
  const int m = marg.dim(), k = keep.dim();
  const Eigen::MatrixXd Hmm = 0.5 * (H.topLeftCorner(m, m) + H.topLeftCorner(m, m).transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es_m(Hmm);
  const double lmax_m = std::max(es_m.eigenvalues().maxCoeff(), 1e-300);
  const Eigen::VectorXd inv_l =
      (es_m.eigenvalues().array() > eps * lmax_m).select(es_m.eigenvalues().cwiseInverse(), 0.0);
  const Eigen::MatrixXd Hmm_inv = es_m.eigenvectors() * inv_l.asDiagonal() * es_m.eigenvectors().transpose();
  const Eigen::MatrixXd Hkm = H.bottomLeftCorner(k, m);
  Eigen::MatrixXd Hs = H.bottomRightCorner(k, k) - Hkm * Hmm_inv * Hkm.transpose();
  const Eigen::VectorXd gs = g.tail(k) - Hkm * Hmm_inv * g.head(m);
  Hs = 0.5 * (Hs + Hs.transpose());
  // H* = J^T J with J = sqrt(L) U^T; J^T r0 = g*  ->  r0 = sqrt(L)^-1 U^T g*
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Hs);
  const double lmax = std::max(es.eigenvalues().maxCoeff(), 1e-300);
  const Eigen::ArrayXd l = es.eigenvalues().array();
  const Eigen::VectorXd s = (l > eps * lmax).select(l.sqrt(), 0.0);
  const Eigen::VectorXd s_inv = (l > eps * lmax).select(l.sqrt().inverse(), 0.0);
  Eigen::MatrixXd J = s.asDiagonal() * es.eigenvectors().transpose();
  Eigen::VectorXd r0 = s_inv.asDiagonal() * es.eigenvectors().transpose() * gs;
  return std::make_unique<LinearPrior>(keep.blocks(), std::move(J), std::move(r0));
}

std::unique_ptr<LinearPrior> prior_from_covariance(const std::vector<PriorBlock>& blocks, const Eigen::MatrixXd& cov) {
  const Eigen::Index n = cov.rows();
  const Eigen::LLT<Eigen::MatrixXd> llt(0.5 * (cov + cov.transpose()));
  Eigen::MatrixXd J = llt.matrixL().solve(Eigen::MatrixXd::Identity(n, n));
  return std::make_unique<LinearPrior>(blocks, std::move(J), Eigen::VectorXd::Zero(n));
}

}  // namespace nr5g::factor_graph
