#include "nr5g/nav/measurement_models.hpp"

#include "nr5g/nav/so3.hpp"

namespace nr5g::nav {

Linearized position_model(const NavState& x, const PositionFix& fix, const Eigen::Vector3d& p_AinB, double dt_s,
                          const Eigen::Vector3d& w_B, const Eigen::Vector3d& a_W) {
  const bool antenna = fix.point == FixPoint::Antenna;
  // The lever arm in the body attitude at the fix's time, R Exp(w dt).
  const Eigen::Vector3d lever = antenna ? Eigen::Vector3d(so3::exp_R(w_B * dt_s) * p_AinB) : Eigen::Vector3d::Zero();
  const Eigen::Vector3d h = x.p_BinW + x.v_BinW * dt_s + 0.5 * dt_s * dt_s * a_W + x.R_BtoW * lever;
  Eigen::Matrix<double, 3, 15> H = Eigen::Matrix<double, 3, 15>::Zero();
  H.block<3, 3>(0, kP).setIdentity();
  H.block<3, 3>(0, kV) = Eigen::Matrix3d::Identity() * dt_s;
  // R Exp(dth) l ~ R l + R [dth]x l = R l - R [l]x dth
  H.block<3, 3>(0, kTh) = -x.R_BtoW * so3::skew(lever);
  const int m = fix.planar ? 2 : 3;
  Linearized out;
  out.r = (fix.p_inW - h).head(m);
  out.H = H.topRows(m);
  out.R = fix.cov.topLeftCorner(m, m);
  return out;
}

Linearized body_velocity_model(const NavState& x, const Eigen::Vector3d& v_B, double v_sigma, bool nonholonomic,
                               double nh_sigma) {
  const Eigen::Vector3d h = x.R_BtoW.transpose() * x.v_BinW;
  Linearized out;
  out.H = Eigen::MatrixXd::Zero(3, 15);
  // (R Exp(dth))^T v ~ R^T v - [dth]x R^T v = R^T v + [R^T v]x dth
  out.H.block<3, 3>(0, kTh) = so3::skew(h);
  out.H.block<3, 3>(0, kV) = x.R_BtoW.transpose();
  const Eigen::Vector3d z = nonholonomic ? Eigen::Vector3d(v_B.x(), 0.0, 0.0) : v_B;
  out.r = z - h;
  Eigen::Vector3d sig(v_sigma, v_sigma, v_sigma);
  if (nonholonomic) sig.tail<2>().setConstant(nh_sigma);
  out.R = sig.cwiseAbs2().asDiagonal();
  return out;
}

Linearized gravity_model(const NavState& x, const Eigen::Vector3d& f_B, double sigma_mps2) {
  const Eigen::Vector3d up_W = -gravity_W();
  const Eigen::Vector3d u = x.R_BtoW.transpose() * up_W;
  Linearized out;
  out.r = f_B - (u + x.b_a);
  out.H = Eigen::MatrixXd::Zero(3, 15);
  out.H.block<3, 3>(0, kTh) = so3::skew(u);
  out.H.block<3, 3>(0, kBa).setIdentity();
  out.R = Eigen::Matrix3d::Identity() * sigma_mps2 * sigma_mps2;
  return out;
}

Linearized zero_rate_model(const NavState& x, const Eigen::Vector3d& w_B, double sigma_radps) {
  Linearized out;
  out.r = w_B - x.b_g;
  out.H = Eigen::MatrixXd::Zero(3, 15);
  out.H.block<3, 3>(0, kBg).setIdentity();
  out.R = Eigen::Matrix3d::Identity() * sigma_radps * sigma_radps;
  return out;
}

}  // namespace nr5g::nav
