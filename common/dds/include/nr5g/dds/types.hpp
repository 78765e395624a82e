// Maps each IDL type to its fastddsgen TopicDataType.
#pragma once

#include <fastcdr/exceptions/Exception.h>

#include "nr5g_msg.h"
#include "nr5g_msgPubSubTypes.h"

namespace nr5g::dds {

/// The generated type support, except that a payload that does not decode
/// is refused (false: Fast DDS drops the sample) rather than thrown at.
/// fastddsgen's deserialize catches only NotEnoughMemoryException; Fast
/// CDR throws BadParamException for a non-zero first encapsulation byte,
/// an unknown encapsulation kind or a boolean byte other than 0/1, and
/// that exception would leave take_next_sample() (and Fast DDS's key
/// computation) in the receive thread: one malformed sample from any
/// writer would end the process (std::terminate). Found by the fuzz
/// harness msg_convert (docs/results/2026-12-18-fuzzing.md).
template <class Generated>
class Guarded : public Generated {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return Generated::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }
};

template <class T>
struct TypeSupport;  // undefined for types outside the contract

#define NR5G_DDS_TYPE(T)                              \
  template <>                                         \
  struct TypeSupport<nr5g::msg::T> {                  \
    using PubSub = Guarded<nr5g::msg::T##PubSubType>; \
  };

NR5G_DDS_TYPE(GroundTruthBatch)
NR5G_DDS_TYPE(ImuBatch)
NR5G_DDS_TYPE(WheelOdomBatch)
NR5G_DDS_TYPE(CellInfo)
NR5G_DDS_TYPE(PrsObservation)
NR5G_DDS_TYPE(UeMeasurements)
NR5G_DDS_TYPE(UeFix)
NR5G_DDS_TYPE(PruCorrections)
NR5G_DDS_TYPE(PoseEstimateBatch)
NR5G_DDS_TYPE(RssiPose)
NR5G_DDS_TYPE(RadioMapTile)
NR5G_DDS_TYPE(ProcessStatus)
NR5G_DDS_TYPE(Progress)

#undef NR5G_DDS_TYPE

}  // namespace nr5g::dds
