// Typed endpoints compiled once for the shells (participant_impl.hpp): PoseEstimateBatch RssiPose RadioMapTile.
#include "nr5g/dds/participant_impl.hpp"

NR5G_DDS_INSTANTIATE_BATCH_ENDPOINTS(nr5g::msg::PoseEstimateBatch)
NR5G_DDS_INSTANTIATE_ENDPOINTS(nr5g::msg::RssiPose)
NR5G_DDS_INSTANTIATE_ENDPOINTS(nr5g::msg::RadioMapTile)
