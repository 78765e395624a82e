// bound.csv (gnb_emulator, docs/evaluation.md): per PRS epoch the horizontal
// error bound HEB; here only its stamp and value are read.
#pragma once

#include <string>
#include <vector>

#include "nr5g/common/time.hpp"

namespace nr5g::eval {

struct HebSample {
  time::Ns stamp_ns;
  double heb_m;  // NaN when no gNB transmitted
};

/// Reads the stamp_s and heb_m columns (found by header name); throws
/// std::runtime_error naming the file when they are missing.
std::vector<HebSample> read_heb(const std::string& bound_csv);

struct BoundStats {
  std::size_t epochs = 0;  // epochs with a finite HEB in the span
  double heb_rms_m = 0.0;  // sqrt(mean HEB^2); NaN when epochs == 0
};

/// RMS of the finite HEBs with stamps in [t_from, t_to].
BoundStats heb_rms(const std::vector<HebSample>& heb, time::Ns t_from = INT64_MIN, time::Ns t_to = INT64_MAX);

}  // namespace nr5g::eval
