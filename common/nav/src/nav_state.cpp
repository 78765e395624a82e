#include "nr5g/nav/nav_state.hpp"

#include "nr5g/nav/so3.hpp"

namespace nr5g::nav {

NavState boxplus(const NavState& x, const Vec15& dx) {
  NavState y = x;
  y.R_BtoW = x.R_BtoW * so3::exp_R(dx.segment<3>(kTh));
  y.p_BinW += dx.segment<3>(kP);
  y.v_BinW += dx.segment<3>(kV);
  y.b_g += dx.segment<3>(kBg);
  y.b_a += dx.segment<3>(kBa);
  return y;
}

Mat15 error_transition(const Eigen::Matrix3d& Rm, const Eigen::Vector3d& acc, const Eigen::Vector3d& w, double dt) {
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  Mat15 F = Mat15::Identity();
  F.block<3, 3>(kTh, kTh) = so3::exp_R(w * dt).transpose();
  F.block<3, 3>(kTh, kBg) = -so3::jr(w * dt) * dt;
  const Eigen::Matrix3d RA = Rm * so3::skew(acc);
  F.block<3, 3>(kV, kTh) = -RA * dt;
  F.block<3, 3>(kV, kBa) = -Rm * dt;
  F.block<3, 3>(kP, kTh) = -0.5 * RA * dt * dt;
  F.block<3, 3>(kP, kV) = I * dt;
  F.block<3, 3>(kP, kBa) = -0.5 * Rm * dt * dt;
  return F;
}

Mat15 process_noise(double dt, const ImuNoise& noise, double noise_scale) {
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const double s2 = noise_scale * noise_scale;
  const double qa = s2 * noise.accelerometer_noise_density * noise.accelerometer_noise_density;
  const double qg = s2 * noise.gyroscope_noise_density * noise.gyroscope_noise_density;
  const double qba = noise.accelerometer_random_walk * noise.accelerometer_random_walk;
  const double qbg = noise.gyroscope_random_walk * noise.gyroscope_random_walk;
  Mat15 Q = Mat15::Zero();
  Q.block<3, 3>(kTh, kTh) = qg * dt * I;
  Q.block<3, 3>(kV, kV) = qa * dt * I;
  Q.block<3, 3>(kP, kP) = qa * dt * dt * dt / 4.0 * I;
  Q.block<3, 3>(kP, kV) = qa * dt * dt / 2.0 * I;
  Q.block<3, 3>(kV, kP) = qa * dt * dt / 2.0 * I;
  Q.block<3, 3>(kBg, kBg) = qbg * dt * I;
  Q.block<3, 3>(kBa, kBa) = qba * dt * I;
  return Q;
}

void propagate(NavState& x, Mat15* P, const Eigen::Vector3d& f0_B, const Eigen::Vector3d& w0_B,
               const Eigen::Vector3d& f1_B, const Eigen::Vector3d& w1_B, double dt, const ImuNoise& noise,
               double noise_scale) {
  const Eigen::Vector3d w = 0.5 * (w0_B + w1_B) - x.b_g;
  const Eigen::Matrix3d R0 = x.R_BtoW;
  const Eigen::Matrix3d dR = so3::exp_R(w * dt);
  const Eigen::Matrix3d R1 = R0 * dR;
  const Eigen::Vector3d a0 = R0 * (f0_B - x.b_a) + gravity_W();
  const Eigen::Vector3d a1 = R1 * (f1_B - x.b_a) + gravity_W();
  x.p_BinW += x.v_BinW * dt + (a0 / 3.0 + a1 / 6.0) * dt * dt;
  x.v_BinW += 0.5 * (a0 + a1) * dt;
  x.R_BtoW = R1;

  if (P == nullptr) return;
  const Eigen::Vector3d acc = 0.5 * (f0_B + f1_B) - x.b_a;
  const Eigen::Matrix3d Rm = R0 * so3::exp_R(0.5 * w * dt);  // mid-interval attitude
  const Mat15 F = error_transition(Rm, acc, w, dt);
  const Mat15 Q = process_noise(dt, noise, noise_scale);
  *P = F * (*P) * F.transpose() + Q;
  *P = 0.5 * (*P + P->transpose());
}

PoseWithCov make_pose(time::Ns stamp_ns, const NavState& x, const Mat15& P, const nav::ImuSample& imu) {
  PoseWithCov out;
  out.stamp_ns = stamp_ns;
  out.p_BinW = x.p_BinW;
  out.q_BtoW = Eigen::Quaterniond(x.R_BtoW).normalized();
  out.v_BinW = x.v_BinW;
  out.w_BinB = imu.w_B - x.b_g;
  out.a_BinW = x.R_BtoW * (imu.f_B - x.b_a) + gravity_W();
  out.cov_p_theta.block<3, 3>(0, 0) = P.block<3, 3>(kP, kP);
  out.cov_p_theta.block<3, 3>(0, 3) = P.block<3, 3>(kP, kTh);
  out.cov_p_theta.block<3, 3>(3, 0) = P.block<3, 3>(kTh, kP);
  out.cov_p_theta.block<3, 3>(3, 3) = P.block<3, 3>(kTh, kTh);
  out.cov_v = P.block<3, 3>(kV, kV);
  out.b_g = x.b_g;
  out.b_a = x.b_a;
  return out;
}

}  // namespace nr5g::nav
