#include "nr5g/factor_graph/imu_factor.hpp"
#include "nr5g/nav/nav_state.hpp"

#include <Eigen/Cholesky>

#include "nr5g/factor_graph/so3_manifold.hpp"
#include "nr5g/nav/so3.hpp"

namespace nr5g::factor_graph {

namespace so3 = nav::so3;
using namespace nav;  // kTh, kP, kV, kBg, kBa

namespace {
using Mat15x3 = Eigen::Matrix<double, 15, 3>;
}

ImuFactor::ImuFactor(std::shared_ptr<const Preintegration> pre) : pre_(std::move(pre)) {
  // Sigma = L L^T  ->  sqrt_info = L^-1 (|L^-1 r|^2 = r^T Sigma^-1 r)
  Mat15 cov = pre_->covariance();
  cov += Mat15::Identity() * 1e-14;  // keeps an (almost) zero-noise test case factorisable
  const Eigen::LLT<Mat15> llt(cov);
  sqrt_info_ = llt.matrixL().solve(Mat15::Identity());
}

bool ImuFactor::Evaluate(double const* const* par, double* residuals, double** jac) const {
  const Eigen::Map<const Eigen::Quaterniond> qi(par[0]), qj(par[4]);
  const Eigen::Map<const Eigen::Vector3d> pi(par[1]), vi(par[2]), pj(par[5]), vj(par[6]);
  const Eigen::Map<const Eigen::Vector3d> bgi(par[3]), bai(par[3] + 3), bgj(par[7]), baj(par[7] + 3);
  const Eigen::Matrix3d Ri = qi.toRotationMatrix(), Rj = qj.toRotationMatrix();
  const Eigen::Matrix3d RiT = Ri.transpose();
  const double T = pre_->dt();
  const Eigen::Vector3d dbg = bgi - pre_->b_g_lin();
  const Eigen::Matrix<double, 9, 6> Jb = pre_->bias_jacobian();
  const Eigen::Matrix3d J_R_bg = Jb.block<3, 3>(kTh, 0);

  const Eigen::Matrix3d dRc = pre_->dR_corrected(bgi);
  const Eigen::Vector3d dpc = pre_->dp_corrected(bgi, bai);
  const Eigen::Vector3d dvc = pre_->dv_corrected(bgi, bai);
  const Eigen::Vector3d dp_W = pj - pi - vi * T - 0.5 * nav::gravity_W() * T * T;
  const Eigen::Vector3d dv_W = vj - vi - nav::gravity_W() * T;

  Eigen::Matrix<double, 15, 1> r;
  const Eigen::Vector3d r_th = so3::log_R(dRc.transpose() * RiT * Rj);
  r.segment<3>(kTh) = r_th;
  r.segment<3>(kP) = RiT * dp_W - dpc;
  r.segment<3>(kV) = RiT * dv_W - dvc;
  r.segment<3>(kBg) = bgj - bgi;
  r.segment<3>(kBa) = baj - bai;
  {
    Eigen::Map<Eigen::Matrix<double, 15, 1>> out_(residuals);
    out_ = sqrt_info_ * r;
  }
  if (jac == nullptr) return true;

  const Eigen::Matrix3d Jri = so3::jr_inv(r_th);
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  if (jac[0] != nullptr) {  // theta_i
    Mat15x3 J = Mat15x3::Zero();
    J.block<3, 3>(kTh, 0) = -Jri * Rj.transpose() * Ri;
    J.block<3, 3>(kP, 0) = so3::skew(RiT * dp_W);
    J.block<3, 3>(kV, 0) = so3::skew(RiT * dv_W);
    {
      Eigen::Map<Eigen::Matrix<double, 15, 4, Eigen::RowMajor>> out_(jac[0]);
      out_ = tangent_to_ambient<15>(sqrt_info_ * J, Eigen::Quaterniond(qi));
    }
  }
  if (jac[1] != nullptr) {  // p_i
    Mat15x3 J = Mat15x3::Zero();
    J.block<3, 3>(kP, 0) = -RiT;
    {
      Eigen::Map<Eigen::Matrix<double, 15, 3, Eigen::RowMajor>> out_(jac[1]);
      out_ = sqrt_info_ * J;
    }
  }
  if (jac[2] != nullptr) {  // v_i
    Mat15x3 J = Mat15x3::Zero();
    J.block<3, 3>(kP, 0) = -RiT * T;
    J.block<3, 3>(kV, 0) = -RiT;
    {
      Eigen::Map<Eigen::Matrix<double, 15, 3, Eigen::RowMajor>> out_(jac[2]);
      out_ = sqrt_info_ * J;
    }
  }
  if (jac[3] != nullptr) {  // b_i = [b_g, b_a]
    Eigen::Matrix<double, 15, 6> J = Eigen::Matrix<double, 15, 6>::Zero();
    const Eigen::Matrix3d E = so3::exp_R(r_th);
    J.block<3, 3>(kTh, 0) = -Jri * E.transpose() * so3::jr(J_R_bg * dbg) * J_R_bg;
    J.block<3, 3>(kP, 0) = -Jb.block<3, 3>(kP, 0);
    J.block<3, 3>(kP, 3) = -Jb.block<3, 3>(kP, 3);
    J.block<3, 3>(kV, 0) = -Jb.block<3, 3>(kV, 0);
    J.block<3, 3>(kV, 3) = -Jb.block<3, 3>(kV, 3);
    J.block<3, 3>(kBg, 0) = -I;
    J.block<3, 3>(kBa, 3) = -I;
    {
      Eigen::Map<Eigen::Matrix<double, 15, 6, Eigen::RowMajor>> out_(jac[3]);
      out_ = sqrt_info_ * J;
    }
  }
  if (jac[4] != nullptr) {  // theta_j
    Mat15x3 J = Mat15x3::Zero();
    J.block<3, 3>(kTh, 0) = Jri;
    {
      Eigen::Map<Eigen::Matrix<double, 15, 4, Eigen::RowMajor>> out_(jac[4]);
      out_ = tangent_to_ambient<15>(sqrt_info_ * J, Eigen::Quaterniond(qj));
    }
  }
  if (jac[5] != nullptr) {  // p_j
    Mat15x3 J = Mat15x3::Zero();
    J.block<3, 3>(kP, 0) = RiT;
    {
      Eigen::Map<Eigen::Matrix<double, 15, 3, Eigen::RowMajor>> out_(jac[5]);
      out_ = sqrt_info_ * J;
    }
  }
  if (jac[6] != nullptr) {  // v_j
    Mat15x3 J = Mat15x3::Zero();
    J.block<3, 3>(kV, 0) = RiT;
    {
      Eigen::Map<Eigen::Matrix<double, 15, 3, Eigen::RowMajor>> out_(jac[6]);
      out_ = sqrt_info_ * J;
    }
  }
  if (jac[7] != nullptr) {  // b_j
    Eigen::Matrix<double, 15, 6> J = Eigen::Matrix<double, 15, 6>::Zero();
    J.block<3, 3>(kBg, 0) = I;
    J.block<3, 3>(kBa, 3) = I;
    {
      Eigen::Map<Eigen::Matrix<double, 15, 6, Eigen::RowMajor>> out_(jac[7]);
      out_ = sqrt_info_ * J;
    }
  }
  return true;
}

}  // namespace nr5g::factor_graph
