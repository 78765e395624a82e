// SO(3) helpers shared by the EKF and the smoother (docs/estimation.md, "SO(3)").
//
// Convention everywhere: rotations are perturbed on the right (in the body
// frame), R = R_hat Exp(dtheta), as in Forster et al. (on-manifold
// preintegration) and the smoother's quaternion manifold.
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace nr5g::nav::so3 {

inline Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d m;
  m << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return m;
}

/// Exp: rotation vector -> unit quaternion (Taylor series near 0).
inline Eigen::Quaterniond exp_q(const Eigen::Vector3d& w) {
  const double th = w.norm();
  if (th < 1e-8) {
    Eigen::Quaterniond q(1.0, 0.5 * w.x(), 0.5 * w.y(), 0.5 * w.z());
    return q.normalized();
  }
  const Eigen::Vector3d ax = w / th;
  const double s = std::sin(0.5 * th);
  return Eigen::Quaterniond(std::cos(0.5 * th), s * ax.x(), s * ax.y(), s * ax.z());
}

inline Eigen::Matrix3d exp_R(const Eigen::Vector3d& w) { return exp_q(w).toRotationMatrix(); }

/// Log: unit quaternion -> rotation vector in [-pi, pi] (shortest arc).
inline Eigen::Vector3d log_q(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in;
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d v = q.vec();
  const double n = v.norm();
  if (n < 1e-10) return 2.0 * v / q.w();
  const double th = 2.0 * std::atan2(n, q.w());
  return th * v / n;
}

inline Eigen::Vector3d log_R(const Eigen::Matrix3d& R) { return log_q(Eigen::Quaterniond(R)); }

/// Right Jacobian Jr(w): Exp(w + dw) ~ Exp(w) Exp(Jr(w) dw).
inline Eigen::Matrix3d jr(const Eigen::Vector3d& w) {
  const double th = w.norm();
  const Eigen::Matrix3d W = skew(w);
  if (th < 1e-6) return Eigen::Matrix3d::Identity() - 0.5 * W + W * W / 6.0;
  const double th2 = th * th;
  return Eigen::Matrix3d::Identity() - (1.0 - std::cos(th)) / th2 * W + (th - std::sin(th)) / (th2 * th) * W * W;
}

/// Inverse of the right Jacobian: Log(Exp(w) Exp(dw)) ~ w + Jr^-1(w) dw.
inline Eigen::Matrix3d jr_inv(const Eigen::Vector3d& w) {
  const double th = w.norm();
  const Eigen::Matrix3d W = skew(w);
  if (th < 1e-6) return Eigen::Matrix3d::Identity() + 0.5 * W + W * W / 12.0;
  const double th2 = th * th;
  return Eigen::Matrix3d::Identity() + 0.5 * W + (1.0 / th2 - (1.0 + std::cos(th)) / (2.0 * th * std::sin(th))) * W * W;
}

/// Yaw (rotation about W z) of R_BtoW, ZYX convention.
inline double yaw_of(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

/// R_BtoW from ZYX Euler angles (yaw about z, then pitch about y, then roll about x).
inline Eigen::Matrix3d from_rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

/// Roll and pitch (ZYX) of R_BtoW.
inline Eigen::Vector2d roll_pitch_of(const Eigen::Matrix3d& R) {
  return Eigen::Vector2d(std::atan2(R(2, 1), R(2, 2)), std::asin(std::max(-1.0, std::min(1.0, -R(2, 0)))));
}

/// Rotation with zero yaw whose body z axis points along the measured
/// "up" direction f_B (specific force at rest: f_B = R^T (0, 0, g)).
inline Eigen::Matrix3d level_from_specific_force(const Eigen::Vector3d& f_B) {
  const Eigen::Vector3d u = f_B.normalized();
  const double roll = std::atan2(u.y(), u.z());
  const double pitch = std::atan2(-u.x(), std::sqrt(u.y() * u.y() + u.z() * u.z()));
  return from_rpy(roll, pitch, 0.0);
}

}  // namespace nr5g::nav::so3
