// Quality figures of a fix for nr5g/ue_fix: range residual RMS (metres) and
// HDOP at the fix, from the ranges the solver used.
#pragma once

#include <vector>

#include "nr5g/radio/cells.hpp"
#include "nr5g/ue_receiver/ue_receiver.hpp"

namespace nr5g::ue_receiver {

struct FixQuality {
  double residual_rms_m = 0.0;
  double hdop = 0.0;
  std::size_t n_used = 0;
};

/// `result.reason` must be None. Ranges with a reject reason are ignored.
FixQuality fix_quality(const FixResult& result, const std::vector<radio::CellConfig>& cells, bool tdoa);

}  // namespace nr5g::ue_receiver
