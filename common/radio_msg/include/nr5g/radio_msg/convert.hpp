// Radio structs <-> wire types (idl/nr5g_msg.idl).
#pragma once

#include <cstdint>

#include "nr5g/radio/cells.hpp"
#include "nr5g/radio/measurements.hpp"
#include "nr5g/radio/observation.hpp"
#include "nr5g/radio/pru_corrections.hpp"
#include "nr5g_msg.h"

namespace nr5g::radio_msg {

/// `n_cells`: how many cells the network announces in all; `version`: of
/// this announcement (a receiver takes a moved gNB only with a higher one).
msg::CellInfo to_msg(const radio::RadioConfig& radio, const radio::CellConfig& cell, uint32_t n_cells, int64_t stamp_ns,
                     uint32_t version = 1);
radio::CellConfig from_msg(const msg::CellInfo& m);

/// Fills `out` (reusing its RE buffer). Throws std::length_error when the
/// observation has more REs than the wire type's bound.
void to_msg(const radio::PrsObservation& obs, uint32_t robot_id, msg::PrsObservation& out);
radio::PrsObservation from_msg(const msg::PrsObservation& m);

/// Fills `out`; gNBs beyond the wire type's bound (MAX_GNB) are dropped.
void to_msg(const radio::MeasurementEpoch& e, uint32_t robot_id, msg::UeMeasurements& out);
radio::MeasurementEpoch from_msg(const msg::UeMeasurements& m);

/// Fills `out`; gNBs beyond MAX_GNB are dropped.
void to_msg(const radio::PruCorrections& c, msg::PruCorrections& out);
radio::PruCorrections from_msg(const msg::PruCorrections& m);

}  // namespace nr5g::radio_msg
