// Speed along the path, in two steps:
//  1. a raw profile s_r(t) with piecewise-constant acceleration between time
//     knots (s = s_i + v_i tau + a_i tau^2 / 2), from the curvature speed limit
//     sqrt(0.95 a_lat / |kappa|) and forward/backward passes with |a| <= a_max
//     on a 0.1 m arc-length grid;
//  2. a moving average over T = 0.5 s: s(t) = (1/T) int_{t-T}^{t} s_r, so
//     s' = (s_r(t) - s_r(t-T)) / T, s'' = (v_r(t) - v_r(t-T)) / T: acceleration
//     is continuous (no steps in the specific force), jerk <= 2 a_max / T, and
//     speed and |acceleration| stay within the raw bounds. Evaluated exactly
//     from the cumulative integral of s_r (a cubic per knot interval).
// Still periods at the start and the end.
#pragma once

#include <vector>

#include "nr5g/robot_sim/planar_path.hpp"

namespace nr5g::sim {

class SpeedProfile {
 public:
  struct State {
    double s, v, a;  ///< arc length, speed, longitudinal acceleration
  };
  SpeedProfile(const PlanarPath& path, double max_speed_mps, double max_accel_mps2, double max_lateral_accel_mps2,
               double start_still_s, double end_still_s);

  /// t in seconds of scenario time (clamped to the run).
  State at(double t_s) const;
  /// First time the robot reaches arc length s (s in [0, length]).
  double time_at(double s) const;
  double duration_s() const { return start_still_s_ + motion_s_ + kSmoothingS + end_still_s_; }
  double motion_start_s() const { return start_still_s_; }

 private:
  static constexpr double kSmoothingS = 0.5;
  struct Knot {
    double t, s, v, a, integral;  ///< t relative to the motion start; integral of s_r to t
  };
  struct Raw {
    double s, v, integral;
  };
  Raw raw(double tau) const;
  std::vector<Knot> knots_;
  double start_still_s_, end_still_s_, motion_s_ = 0.0, length_m_, integral_end_ = 0.0;
};

}  // namespace nr5g::sim
