// Typed endpoints compiled once for the shells (participant_impl.hpp): GroundTruthBatch ImuBatch WheelOdomBatch.
#include "nr5g/dds/participant_impl.hpp"

NR5G_DDS_INSTANTIATE_BATCH_ENDPOINTS(nr5g::msg::GroundTruthBatch)
NR5G_DDS_INSTANTIATE_BATCH_ENDPOINTS(nr5g::msg::ImuBatch)
NR5G_DDS_INSTANTIATE_BATCH_ENDPOINTS(nr5g::msg::WheelOdomBatch)
