// Maps each IDL type to its fastddsgen TopicDataType.
#pragma once

#include "nr5g_msg.h"
#include "nr5g_msgPubSubTypes.h"

namespace nr5g::dds {

template <class T>
struct TypeSupport;  // undefined for types outside the contract

#define NR5G_DDS_TYPE(T)                     \
  template <>                                \
  struct TypeSupport<nr5g::msg::T> {         \
    using PubSub = nr5g::msg::T##PubSubType; \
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
