// Timing and size of the smoother's last keyframe update, apart from the
// window (keyframe_window.hpp, Ceres) so that smoother.hpp need not include it.
#pragma once

#include <cstdint>

namespace nr5g::factor_graph {

/// Timing and size of the last keyframe update (benchmarks, logs).
struct UpdateStats {
  double solve_ms = 0.0;  ///< optimisation
  double total_ms = 0.0;  ///< keyframe creation to output reset
  int iterations = 0;
  int window = 0;
  double initial_cost = 0.0, final_cost = 0.0;
  bool usable = false;  ///< Ceres reported a usable solution
  uint64_t keyframes = 0;
};

}  // namespace nr5g::factor_graph
