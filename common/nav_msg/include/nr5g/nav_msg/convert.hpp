// Estimator structs <-> wire types (idl/nr5g_msg.idl).
#pragma once

#include <cstdint>

#include "nr5g/nav/measurements.hpp"
#include "nr5g/nav/samples.hpp"
#include "nr5g_msg.h"

namespace nr5g::nav_msg {

nav::ImuSample from_msg(const msg::Imu& m);
nav::OdomSample from_msg(const msg::WheelOdom& m);
/// A 5G fix of the UE antenna.
nav::PositionFix from_msg(const msg::UeFix& m);
/// A pose of the base (the EKF's ue_pose) as an absolute position.
nav::PositionFix position_of(const msg::PoseEstimate& m);
/// A BEB RSSI pose of the base; planar when its z variance is not finite or <= 0.
nav::PositionFix from_msg(const msg::RssiPose& m);
/// Fills `out`; the covariance is rotated from the estimator's body-frame
/// attitude error to the wire's world-frame one (docs/conventions.md).
void to_msg(const nav::PoseWithCov& s, uint32_t robot_id, msg::PoseEstimate& out);

}  // namespace nr5g::nav_msg
