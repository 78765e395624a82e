#include "nr5g/gnb_emulator/los_model.hpp"

#include <algorithm>
#include <cmath>

namespace nr5g::gnb_emulator {

bool segment_hits_box(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Blocker& box) {
  // Slab method on p(t) = a + t·(b − a), t in [0, 1].
  const double lo[3] = {box.x_lo_m, box.y_lo_m, box.z_lo_m};
  const double hi[3] = {box.x_hi_m, box.y_hi_m, box.z_hi_m};
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double d = b[k] - a[k];
    if (std::abs(d) < 1e-15) {
      if (a[k] < lo[k] || a[k] > hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - a[k]) / d, tb = (hi[k] - a[k]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

LosStateField::LosStateField(radio::Environment env, double correlation_m, int n_sinusoids, uint64_t seed)
    : env_(env), g_(1.0, correlation_m, n_sinusoids, seed) {}

double LosStateField::uniform_at(double x_m, double y_m) const {
  return 0.5 * std::erfc(-g_.at(x_m, y_m) / std::sqrt(2.0));
}

bool LosStateField::los(double x_m, double y_m, double d2d_m) const {
  return uniform_at(x_m, y_m) < radio::los_probability(env_, d2d_m);
}

}  // namespace nr5g::gnb_emulator
