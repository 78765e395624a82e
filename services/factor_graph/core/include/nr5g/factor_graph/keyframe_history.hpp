// The smoothed trajectory: every keyframe's final state once it has been
// marginalised out of the window, and the TUM file of it with the window's
// current estimates appended. Design: docs/estimation.md ("History").
#pragma once

#include <string>
#include <vector>

#include "nr5g/common/time.hpp"
#include "nr5g/nav/nav_state.hpp"

namespace nr5g::factor_graph {

/// An optimised keyframe state (the smoothed trajectory once it left the window).
struct KeyframeState {
  time::Ns stamp_ns = 0;
  nav::NavState x;
  double clock_bias_m = 0.0;
  bool coasting = false;
  nav::Mat15 cov = nav::Mat15::Identity();  ///< when it was the newest
};

class KeyframeHistory {
 public:
  /// A keyframe leaving the window: its state is final.
  void add(const KeyframeState& s) { states_.push_back(s); }
  /// The marginalised states, then `window` (the window's current estimates, oldest first).
  std::vector<KeyframeState> with(const std::vector<KeyframeState>& window) const;
  /// Writes with(window) as TUM lines "t x y z qx qy qz qw" (t in seconds).
  bool write_tum(const std::string& path, const std::vector<KeyframeState>& window) const;

 private:
  std::vector<KeyframeState> states_;
};

}  // namespace nr5g::factor_graph
