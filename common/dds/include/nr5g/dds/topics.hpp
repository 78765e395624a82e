// The topics of the wire contract and the QoS intent each one uses
// (config/dds/qos.xml defines the intents; docs/topics.md is the table).
#pragma once

#include <string_view>

namespace nr5g::dds {

struct TopicSpec {
  const char* name;
  const char* intent;  // data_writer / data_reader profile name in qos.xml
  /// A stream (every sample matters, from the first: sensors, epochs,
  /// estimates), not state a late joiner takes the last of (latched,
  /// status, progress). A stream reader counts what it missed of a writer
  /// it matched late (EndpointCounters::joined_late).
  constexpr bool stream() const {
    const std::string_view i = intent;
    return i != "latched" && i != "status" && i != "progress";
  }
};

namespace topic {
inline constexpr TopicSpec kGroundTruth{"nr5g/ground_truth", "evaluation"};
inline constexpr TopicSpec kImu{"nr5g/imu", "sensor_200hz"};
inline constexpr TopicSpec kWheelOdom{"nr5g/wheel_odom", "sensor_50hz"};
inline constexpr TopicSpec kCellInfo{"nr5g/cell_info", "latched"};
inline constexpr TopicSpec kPrs{"nr5g/prs", "radio_epoch"};
inline constexpr TopicSpec kUeMeasurements{"nr5g/ue_measurements", "radio_epoch"};
inline constexpr TopicSpec kUeFix{"nr5g/ue_fix", "radio_epoch"};
inline constexpr TopicSpec kUePose{"nr5g/ue_pose", "estimate_200hz"};
inline constexpr TopicSpec kLocalization{"nr5g/localization", "estimate_200hz"};
inline constexpr TopicSpec kRssiPose{"nr5g/rssi_pose", "radio_epoch"};
inline constexpr TopicSpec kPruCorrections{"nr5g/pru_corrections", "latched"};
inline constexpr TopicSpec kRadioMap{"nr5g/radio_map", "latched"};
inline constexpr TopicSpec kStatus{"nr5g/status", "status"};
inline constexpr TopicSpec kProgress{"nr5g/progress", "progress"};
}  // namespace topic

}  // namespace nr5g::dds
