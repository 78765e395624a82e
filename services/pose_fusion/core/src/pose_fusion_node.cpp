#include "nr5g/pose_fusion/pose_fusion_node.hpp"

namespace nr5g::pose_fusion {

void PoseFusionNode::imu(const nav::ImuSample& s) {
  ekf_.process_imu(s);
  if (const nav::EkfHealth h = ekf_.health(); h != health_) {
    const nav::EkfHealth from = health_;
    health_ = h;
    if (sink_.health) sink_.health(from, h, ekf_.health_reason(), ekf_.stamp_ns());
  }
  const auto p = ekf_.state();
  if (!p.valid) {  // initialising, or diverged: not published
    if (ekf_.initialised()) ++withheld_;
    return;
  }
  ++published_;
  if (sink_.pose) sink_.pose(p);
}

}  // namespace nr5g::pose_fusion
