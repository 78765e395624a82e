#include "nr5g/factor_graph/preintegration.hpp"
#include "nr5g/nav/nav_state.hpp"

#include "nr5g/nav/so3.hpp"

namespace nr5g::factor_graph {

namespace so3 = nav::so3;
using namespace nav;  // kTh, kP, ... offsets

Preintegration::Preintegration(const ImuNoise& noise, const Eigen::Vector3d& b_g, const Eigen::Vector3d& b_a)
    : noise_(noise), bg_(b_g), ba_(b_a) {
  reset();
}

void Preintegration::reset() {
  dt_ = 0.0;
  dR_.setIdentity();
  dp_.setZero();
  dv_.setZero();
  cov_.setZero();
  jac_.setIdentity();
}

void Preintegration::integrate(double dt, const Eigen::Vector3d& f0, const Eigen::Vector3d& w0,
                               const Eigen::Vector3d& f1, const Eigen::Vector3d& w1, double noise_scale) {
  const Step s{dt, f0, w0, f1, w1, noise_scale};
  steps_.push_back(s);
  step(s);
}

void Preintegration::step(const Step& s) {
  const double dt = s.dt;
  const Eigen::Vector3d w = 0.5 * (s.w0 + s.w1) - bg_;
  const Eigen::Matrix3d dR1 = dR_ * so3::exp_R(w * dt);
  const Eigen::Vector3d a0 = dR_ * (s.f0 - ba_);
  const Eigen::Vector3d a1 = dR1 * (s.f1 - ba_);
  const Eigen::Vector3d acc = 0.5 * (s.f0 + s.f1) - ba_;
  const Eigen::Matrix3d Rm = dR_ * so3::exp_R(0.5 * w * dt);
  const Mat15 F = error_transition(Rm, acc, w, dt);
  dp_ += dv_ * dt + (a0 / 3.0 + a1 / 6.0) * dt * dt;
  dv_ += 0.5 * (a0 + a1) * dt;
  dR_ = dR1;
  dt_ += dt;
  jac_ = F * jac_;
  cov_ = F * cov_ * F.transpose() + process_noise(dt, noise_, s.noise_scale);
  cov_ = 0.5 * (cov_ + cov_.transpose());
}

void Preintegration::repropagate(const Eigen::Vector3d& b_g, const Eigen::Vector3d& b_a) {
  bg_ = b_g;
  ba_ = b_a;
  reset();
  for (const Step& s : steps_) step(s);
}

Eigen::Matrix3d Preintegration::dR_corrected(const Eigen::Vector3d& b_g) const {
  return dR_ * so3::exp_R(jac_.block<3, 3>(kTh, kBg) * (b_g - bg_));
}

Eigen::Vector3d Preintegration::dp_corrected(const Eigen::Vector3d& b_g, const Eigen::Vector3d& b_a) const {
  return dp_ + jac_.block<3, 3>(kP, kBg) * (b_g - bg_) + jac_.block<3, 3>(kP, kBa) * (b_a - ba_);
}

Eigen::Vector3d Preintegration::dv_corrected(const Eigen::Vector3d& b_g, const Eigen::Vector3d& b_a) const {
  return dv_ + jac_.block<3, 3>(kV, kBg) * (b_g - bg_) + jac_.block<3, 3>(kV, kBa) * (b_a - ba_);
}

NavState Preintegration::predict(const NavState& x) const {
  NavState y = x;
  y.R_BtoW = x.R_BtoW * dR_corrected(x.b_g);
  y.v_BinW = x.v_BinW + nav::gravity_W() * dt_ + x.R_BtoW * dv_corrected(x.b_g, x.b_a);
  y.p_BinW = x.p_BinW + x.v_BinW * dt_ + 0.5 * nav::gravity_W() * dt_ * dt_ + x.R_BtoW * dp_corrected(x.b_g, x.b_a);
  return y;
}

}  // namespace nr5g::factor_graph
