#include "nr5g/robot_sim/speed_profile.hpp"

#include <algorithm>
#include <cmath>

namespace nr5g::sim {

namespace {
constexpr double kGridStepM = 0.1;
// The moving average lets the speed overshoot the raw curvature limit by
// O(a_max T / 8) where the acceleration changes: plan with 5 % margin.
constexpr double kLateralMargin = 0.95;
}  // namespace

SpeedProfile::SpeedProfile(const PlanarPath& path, double max_speed_mps, double max_accel_mps2,
                           double max_lateral_accel_mps2, double start_still_s, double end_still_s)
    : start_still_s_(start_still_s), end_still_s_(end_still_s), length_m_(path.length_m()) {
  const std::size_t n = std::max<std::size_t>(2, static_cast<std::size_t>(std::ceil(length_m_ / kGridStepM)));
  const double ds = length_m_ / static_cast<double>(n);
  auto s_of = [&](std::size_t i) { return ds * static_cast<double>(i); };

  // Curvature limit v <= sqrt(a_lat / |kappa|), with |kappa| the largest at the
  // node and its neighbours: v^2 is linear in s between nodes and kappa
  // piecewise linear, so this keeps v^2 |kappa| <= a_lat (to O(ds^2)) in between.
  std::vector<double> v(n + 1);
  for (std::size_t i = 0; i <= n; ++i) {
    double k = std::abs(path.curvature(s_of(i)));
    if (i > 0) k = std::max(k, std::abs(path.curvature(s_of(i - 1))));
    if (i < n) k = std::max(k, std::abs(path.curvature(s_of(i + 1))));
    v[i] = k > 1e-12 ? std::min(max_speed_mps, std::sqrt(kLateralMargin * max_lateral_accel_mps2 / k)) : max_speed_mps;
  }
  v.front() = 0.0;
  v.back() = 0.0;
  for (std::size_t i = 0; i < n; ++i) v[i + 1] = std::min(v[i + 1], std::sqrt(v[i] * v[i] + 2.0 * max_accel_mps2 * ds));
  for (std::size_t i = n; i > 0; --i) v[i - 1] = std::min(v[i - 1], std::sqrt(v[i] * v[i] + 2.0 * max_accel_mps2 * ds));

  // Constant acceleration on each grid interval: v^2 linear in s.
  double t = 0.0, integral = 0.0;
  knots_.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = (v[i + 1] * v[i + 1] - v[i] * v[i]) / (2.0 * ds);
    knots_.push_back({t, s_of(i), v[i], a, integral});
    const double dt = 2.0 * ds / (v[i] + v[i + 1]);
    integral += s_of(i) * dt + 0.5 * v[i] * dt * dt + a * dt * dt * dt / 6.0;
    t += dt;
  }
  motion_s_ = t;
  integral_end_ = integral;
}

SpeedProfile::Raw SpeedProfile::raw(double tau) const {
  if (tau <= 0.0) return {0.0, 0.0, 0.0};
  if (tau >= motion_s_) return {length_m_, 0.0, integral_end_ + length_m_ * (tau - motion_s_)};
  auto it = std::upper_bound(knots_.begin(), knots_.end(), tau, [](double x, const Knot& k) { return x < k.t; });
  const Knot& k = *(it - 1);
  const double dt = tau - k.t;
  return {k.s + k.v * dt + 0.5 * k.a * dt * dt, k.v + k.a * dt,
          k.integral + k.s * dt + 0.5 * k.v * dt * dt + k.a * dt * dt * dt / 6.0};
}

SpeedProfile::State SpeedProfile::at(double t_s) const {
  const double tau = t_s - start_still_s_;
  if (tau <= 0.0) return {0.0, 0.0, 0.0};
  if (tau >= motion_s_ + kSmoothingS) return {length_m_, 0.0, 0.0};
  const Raw r1 = raw(tau), r0 = raw(tau - kSmoothingS);
  return {std::clamp((r1.integral - r0.integral) / kSmoothingS, 0.0, length_m_),
          std::max(0.0, (r1.s - r0.s) / kSmoothingS), (r1.v - r0.v) / kSmoothingS};
}

double SpeedProfile::time_at(double s) const {
  if (s <= 0.0) return 0.0;
  double lo = start_still_s_, hi = start_still_s_ + motion_s_ + kSmoothingS;
  if (s >= length_m_) return hi;
  // s(t) is non-decreasing: bisection to ~1e-12 s.
  for (int i = 0; i < 64 && hi - lo > 1e-12; ++i) {
    const double mid = 0.5 * (lo + hi);
    (at(mid).s < s ? lo : hi) = mid;
  }
  return hi;
}

}  // namespace nr5g::sim
