// Trajectory metrics. The 2D error of an estimate is taken against ground
// truth linearly interpolated at the estimate's stamp (paper Eq. 17 uses x, y
// only); estimates outside the ground truth's span are not scored.
#pragma once

#include <cstdint>
#include <vector>

#include "nr5g/evaluator/tum.hpp"

namespace nr5g::eval {

struct TrackSummary {
  std::size_t count = 0;
  double duration_s = 0.0;
  double rate_hz = 0.0;        // (count - 1) / duration
  double path_length_m = 0.0;  // 3D
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0, z_min = 0, z_max = 0;
};

TrackSummary summarize(const std::vector<TumPose>& track);

struct Error2d {
  std::size_t count = 0;    // estimates scored
  time::Ns t_first_ns = 0;  // first and last scored stamp (0 when count == 0)
  time::Ns t_last_ns = 0;
  double rate_hz = 0.0;  // (count - 1) / (t_last - t_first)
  double rmse_m = 0.0;   // sqrt(mean |e_xy|^2), Eq. 17
  double mean_m = 0.0;   // mean |e_xy|
  double std_m = 0.0;    // population std of |e_xy|: our reading of Eq. 18
  double max_m = 0.0;
  // The error vector e = est - gt per axis: mean (bias) and population std.
  double mean_x_m = 0.0, mean_y_m = 0.0;
  double std_x_m = 0.0, std_y_m = 0.0;
  /// Eq. 18 exactly as printed: sqrt(mean((e_x - mu_x)^2 (e_y - mu_y)^2)).
  /// The root of a fourth-order cross moment, in m^2, not a deviation
  /// (docs/evaluation.md); kept for transparency only.
  double eq18_as_printed_m2 = 0.0;
};

/// Interpolated ground-truth position at `t`; false when outside the span.
bool interpolate(const std::vector<TumPose>& gt, time::Ns t, Eigen::Vector3d& p);

/// 2D errors of `est` against `gt` over stamps in [t_from, t_to].
Error2d error_2d(const std::vector<TumPose>& gt, const std::vector<TumPose>& est, time::Ns t_from = INT64_MIN,
                 time::Ns t_to = INT64_MAX);

}  // namespace nr5g::eval
