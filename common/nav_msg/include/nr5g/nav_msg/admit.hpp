// The motion inputs of the estimator shells (pose_fusion, factor_graph): an
// IMU or odometry sample of this robot is used only when the kernel can take
// it (nav::invalid of its conversion; refused by that reason, and it takes no
// stamp) and the stamp guard admits it (docs/topics.md, "Stamp rules").
// Header-only: the shells link DDS, this library does not.
#pragma once

#include <cstdint>

#include "nr5g/dds/input_guard.hpp"
#include "nr5g/dds/participant.hpp"
#include "nr5g/nav/validate.hpp"
#include "nr5g/nav_msg/convert.hpp"

namespace nr5g::nav_msg {

/// True when the sample `m` (an nr5g::msg::Imu or WheelOdom) of `robot_id`
/// is to be used; another robot's is ignored, a refused one counted on the
/// reader's status by reason.
template <class Msg>
bool admit_motion(dds::InputGuard& guard, time::StampGuard::StreamId stream, uint32_t robot_id, const Msg& m,
                  const dds::ReceiveInfo& info) {
  if (m.robot_id() != robot_id) return false;
  if (const auto why = nav::invalid(from_msg(m))) {
    info.reject(nav::to_string(*why));
    return false;
  }
  return guard.admit(stream, m.header().stamp_ns(), info.counters);
}

}  // namespace nr5g::nav_msg
