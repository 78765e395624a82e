#include "nr5g/factor_graph/imu_buffer.hpp"

#include <Eigen/Core>

namespace nr5g::factor_graph {

nav::ImuSample ImuBuffer::at(time::Ns t) const {
  if (buf_.empty()) return nav::ImuSample{t, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  if (t <= buf_.front().stamp_ns) {
    nav::ImuSample s = buf_.front();
    s.stamp_ns = t;
    return s;
  }
  for (std::size_t k = 1; k < buf_.size(); ++k) {
    const nav::ImuSample& b = buf_[k];
    if (b.stamp_ns < t) continue;
    const nav::ImuSample& a = buf_[k - 1];
    const double u = static_cast<double>(t - a.stamp_ns) / static_cast<double>(b.stamp_ns - a.stamp_ns);
    return nav::ImuSample{t, (1.0 - u) * a.f_B + u * b.f_B, (1.0 - u) * a.w_B + u * b.w_B};
  }
  nav::ImuSample s = buf_.back();
  s.stamp_ns = t;
  return s;
}

}  // namespace nr5g::factor_graph
