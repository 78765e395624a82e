#include "nr5g/evaluator/metrics.hpp"

#include <algorithm>
#include <cmath>

namespace nr5g::eval {

TrackSummary summarize(const std::vector<TumPose>& track) {
  TrackSummary s;
  s.count = track.size();
  if (track.empty()) return s;
  s.duration_s = time::to_sec(track.back().stamp_ns - track.front().stamp_ns);
  s.rate_hz = s.duration_s > 0 ? static_cast<double>(s.count - 1) / s.duration_s : 0.0;
  s.x_min = s.x_max = track.front().p.x();
  s.y_min = s.y_max = track.front().p.y();
  s.z_min = s.z_max = track.front().p.z();
  for (std::size_t i = 0; i < track.size(); ++i) {
    const auto& p = track[i].p;
    if (i > 0) s.path_length_m += (p - track[i - 1].p).norm();
    s.x_min = std::min(s.x_min, p.x());
    s.x_max = std::max(s.x_max, p.x());
    s.y_min = std::min(s.y_min, p.y());
    s.y_max = std::max(s.y_max, p.y());
    s.z_min = std::min(s.z_min, p.z());
    s.z_max = std::max(s.z_max, p.z());
  }
  return s;
}

bool interpolate(const std::vector<TumPose>& gt, time::Ns t, Eigen::Vector3d& p) {
  if (gt.empty() || t < gt.front().stamp_ns || t > gt.back().stamp_ns) return false;
  const auto it =
      std::lower_bound(gt.begin(), gt.end(), t, [](const TumPose& a, time::Ns b) { return a.stamp_ns < b; });
  if (it->stamp_ns == t || it == gt.begin()) {
    p = it->p;
    return true;
  }
  const auto& a = *(it - 1);
  const auto& b = *it;
  const double u = static_cast<double>(t - a.stamp_ns) / static_cast<double>(b.stamp_ns - a.stamp_ns);
  p = a.p + u * (b.p - a.p);
  return true;
}

Error2d error_2d(const std::vector<TumPose>& gt, const std::vector<TumPose>& est, time::Ns t_from, time::Ns t_to) {
  Error2d e;
  std::vector<Eigen::Vector2d> errs;
  for (const auto& pose : est) {
    if (pose.stamp_ns < t_from || pose.stamp_ns > t_to) continue;
    Eigen::Vector3d p;
    if (!interpolate(gt, pose.stamp_ns, p)) continue;
    if (errs.empty()) e.t_first_ns = pose.stamp_ns;
    e.t_last_ns = pose.stamp_ns;
    errs.push_back((pose.p - p).head<2>());
  }
  e.count = errs.size();
  if (e.count == 0) return e;
  const double n = static_cast<double>(e.count);
  // Two passes (mean, then deviations) keep the std exact for small errors on
  // large offsets, where sum2/n - mean^2 would cancel.
  double sum = 0.0, sum2 = 0.0;
  Eigen::Vector2d mu = Eigen::Vector2d::Zero();
  for (const auto& v : errs) {
    const double d = v.norm();
    sum += d;
    sum2 += d * d;
    e.max_m = std::max(e.max_m, d);
    mu += v;
  }
  mu /= n;
  e.rmse_m = std::sqrt(sum2 / n);
  e.mean_m = sum / n;
  e.mean_x_m = mu.x();
  e.mean_y_m = mu.y();
  double var = 0.0, var_x = 0.0, var_y = 0.0, cross4 = 0.0;
  for (const auto& v : errs) {
    const double dd = v.norm() - e.mean_m;
    const Eigen::Vector2d c = v - mu;
    var += dd * dd;
    var_x += c.x() * c.x();
    var_y += c.y() * c.y();
    cross4 += c.x() * c.x() * c.y() * c.y();
  }
  e.std_m = std::sqrt(var / n);
  e.std_x_m = std::sqrt(var_x / n);
  e.std_y_m = std::sqrt(var_y / n);
  e.eq18_as_printed_m2 = std::sqrt(cross4 / n);
  const double span_s = time::to_sec(e.t_last_ns - e.t_first_ns);
  e.rate_hz = span_s > 0 ? (n - 1.0) / span_s : 0.0;
  return e;
}

}  // namespace nr5g::eval
