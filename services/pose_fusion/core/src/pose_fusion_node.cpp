#include "nr5g/pose_fusion/pose_fusion_node.hpp"

namespace nr5g::pose_fusion {

bool PoseFusionNode::imu(const nav::ImuSample& s) {
  // The filter's own IMU admission (ReplayEkf::process_imu), made here so
  // that a refused sample gives no pose with the previous stamp.
  if (const auto why = nav::invalid(s)) {
    refused_.count(nav::Stream::Imu, *why);
    return false;
  }
  if (last_imu_ns_ != INT64_MIN && s.stamp_ns <= last_imu_ns_) {
    refused_.count(nav::Stream::Imu, nav::Reason::OutOfOrder);
    return false;
  }
  last_imu_ns_ = s.stamp_ns;
  ekf_.process_imu(s);
  if (const nav::EkfHealth h = ekf_.health(); h != health_) {
    const nav::EkfHealth from = health_;
    health_ = h;
    if (sink_.health) sink_.health(from, h, ekf_.health_reason(), ekf_.stamp_ns());
  }
  const auto p = ekf_.state();
  if (!p.valid) {  // initialising, or diverged: not published
    if (ekf_.initialised()) ++withheld_;
    return true;
  }
  ++published_;
  if (sink_.pose) sink_.pose(p);
  return true;
}

nav::Counters PoseFusionNode::counters() const {
  nav::Counters c = ekf_.counters();
  c.merge(refused_);
  return c;
}

}  // namespace nr5g::pose_fusion
