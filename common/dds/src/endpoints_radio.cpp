// Typed endpoints compiled once for the shells (participant_impl.hpp): CellInfo PrsObservation UeMeasurements UeFix
// PruCorrections.
#include "nr5g/dds/participant_impl.hpp"

NR5G_DDS_INSTANTIATE_ENDPOINTS(nr5g::msg::CellInfo)
NR5G_DDS_INSTANTIATE_ENDPOINTS(nr5g::msg::PrsObservation)
NR5G_DDS_INSTANTIATE_ENDPOINTS(nr5g::msg::UeMeasurements)
NR5G_DDS_INSTANTIATE_ENDPOINTS(nr5g::msg::UeFix)
NR5G_DDS_INSTANTIATE_ENDPOINTS(nr5g::msg::PruCorrections)
