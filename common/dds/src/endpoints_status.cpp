// Typed endpoints compiled once for the shells (participant_impl.hpp): ProcessStatus Progress.
#include "nr5g/dds/participant_impl.hpp"

NR5G_DDS_INSTANTIATE_ENDPOINTS(nr5g::msg::ProcessStatus)
NR5G_DDS_INSTANTIATE_ENDPOINTS(nr5g::msg::Progress)
