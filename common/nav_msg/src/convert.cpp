#include "nr5g/nav_msg/convert.hpp"

#include <cmath>

namespace nr5g::nav_msg {
namespace {
Eigen::Vector3d vec(const msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }
msg::Vector3 v3(const Eigen::Vector3d& v) {
  msg::Vector3 m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}
}  // namespace

nav::ImuSample from_msg(const msg::Imu& m) { return {m.header().stamp_ns(), vec(m.f_B()), vec(m.w_B())}; }

nav::OdomSample from_msg(const msg::WheelOdom& m) {
  return {m.header().stamp_ns(), vec(m.v_B()), vec(m.w_B()), m.v_sigma_mps(), m.w_sigma_radps()};
}

nav::PositionFix from_msg(const msg::UeFix& m) {
  nav::PositionFix f;
  f.stamp_ns = m.header().stamp_ns();
  f.p_inW = vec(m.p_AinW());
  for (int i = 0; i < 9; ++i) f.cov(i / 3, i % 3) = m.cov()[static_cast<std::size_t>(i)];
  f.point = nav::FixPoint::Antenna;
  return f;
}

nav::PositionFix position_of(const msg::PoseEstimate& m) {
  nav::PositionFix f;
  f.stamp_ns = m.header().stamp_ns();
  f.p_inW = vec(m.p_BinW());
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) f.cov(i, j) = m.pose_cov()[static_cast<std::size_t>(6 * i + j)];
  f.point = nav::FixPoint::Base;
  return f;
}

nav::PositionFix from_msg(const msg::RssiPose& m) {
  nav::PositionFix f;
  f.stamp_ns = m.header().stamp_ns();
  f.p_inW = vec(m.p_BinW());
  for (int i = 0; i < 9; ++i) f.cov(i / 3, i % 3) = m.cov()[static_cast<std::size_t>(i)];
  f.point = nav::FixPoint::Base;
  f.planar = !(std::isfinite(f.cov(2, 2)) && f.cov(2, 2) > 0.0);
  if (f.planar) {
    f.cov.row(2).setZero();
    f.cov.col(2).setZero();
    f.cov(2, 2) = 1.0;
  }
  return f;
}

void to_msg(const nav::PoseWithCov& s, uint32_t robot_id, msg::PoseEstimate& out) {
  out.robot_id(robot_id);
  out.header().stamp_ns(s.stamp_ns);
  out.p_BinW(v3(s.p_BinW));
  msg::Quaternion q;
  const Eigen::Quaterniond qn = s.q_BtoW.normalized();
  q.x(qn.x());
  q.y(qn.y());
  q.z(qn.z());
  q.w(qn.w());
  out.q_BtoW(q);
  out.v_BinW(v3(s.v_BinW));
  out.w_BinB(v3(s.w_BinB));
  // [dp_W, dtheta_B] -> [dp_W, dtheta_W]: dtheta_W = R dtheta_B.
  Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Identity();
  J.block<3, 3>(3, 3) = qn.toRotationMatrix();
  const Eigen::Matrix<double, 6, 6> C = J * s.cov_p_theta * J.transpose();
  for (int i = 0; i < 36; ++i) out.pose_cov()[static_cast<std::size_t>(i)] = C(i / 6, i % 6);
  for (int i = 0; i < 9; ++i) out.vel_cov()[static_cast<std::size_t>(i)] = s.cov_v(i / 3, i % 3);
  uint32_t flags = 0;
  if (s.coasting) flags |= msg::POSE_NO_RADIO;
  if (!s.valid) flags |= msg::POSE_INITIALISING;
  out.flags(flags);
}

}  // namespace nr5g::nav_msg
