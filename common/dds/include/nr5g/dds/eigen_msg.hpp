// Eigen <-> wire vector and quaternion types, for the shells.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "nr5g_msg.h"

namespace nr5g::dds {

inline msg::Vector3 to_msg(const Eigen::Vector3d& v) {
  msg::Vector3 m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}

inline msg::Quaternion to_msg(const Eigen::Quaterniond& q) {
  msg::Quaternion m;
  m.x(q.x());
  m.y(q.y());
  m.z(q.z());
  m.w(q.w());
  return m;
}

inline Eigen::Vector3d to_eigen(const msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }
inline Eigen::Quaterniond to_eigen(const msg::Quaternion& q) { return {q.w(), q.x(), q.y(), q.z()}; }

}  // namespace nr5g::dds
