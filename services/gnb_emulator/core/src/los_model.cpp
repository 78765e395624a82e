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

double knife_edge_loss_db(double v) {
  if (v <= -0.78) return 0.0;
  return 6.9 + 20.0 * std::log10(std::sqrt((v - 0.1) * (v - 0.1) + 1.0) + v - 0.1);
}

namespace {

struct Edge {
  double v = -1e9;  // Fresnel parameter (the worst point of the edge)
  double h = 0, d1 = 0, d2 = 0;
};

void consider(Edge& e, double h, double d1, double d2, double wavelength_m) {
  if (d1 <= 0.0 || d2 <= 0.0) return;
  const double v = h * std::sqrt(2.0 * (d1 + d2) / (wavelength_m * d1 * d2));
  if (v > e.v) e = {v, h, d1, d2};
}

}  // namespace

Diffraction knife_edge(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Blocker& box, double wavelength_m) {
  const double l3 = (b - a).norm();
  const Eigen::Vector2d a2 = a.head<2>(), d2v = (b - a).head<2>();
  const double l2 = d2v.norm();
  Edge roof, left, right;
  // Roof: the ray's height where it enters and leaves the footprint.
  double t0 = 0.0, t1 = 1.0;
  const double lo[2] = {box.x_lo_m, box.y_lo_m}, hi[2] = {box.x_hi_m, box.y_hi_m};
  for (int k = 0; k < 2; ++k) {
    if (std::abs(d2v[k]) < 1e-15) continue;
    double ta = (lo[k] - a[k]) / d2v[k], tb = (hi[k] - a[k]) / d2v[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  for (double t : {t0, t1})
    consider(roof, box.z_hi_m - (a.z() + t * (b.z() - a.z())), t * l3, (1.0 - t) * l3, wavelength_m);
  // Sides: the corners' perpendicular offsets from the ray in the ground plane.
  if (l2 > 0.0) {
    const Eigen::Vector2d u = d2v / l2, n(-u.y(), u.x());
    for (double x : {box.x_lo_m, box.x_hi_m})
      for (double y : {box.y_lo_m, box.y_hi_m}) {
        const Eigen::Vector2d c = Eigen::Vector2d(x, y) - a2;
        const double along = u.dot(c) / l2;  // fraction of the path
        const double off = n.dot(c);
        consider(off > 0.0 ? left : right, std::abs(off), along * l3, (1.0 - along) * l3, wavelength_m);
      }
  }
  const Edge* best = &roof;
  for (const Edge* e : {&left, &right})
    if (e->v > -1e8 && e->v < best->v) best = e;
  Diffraction d;
  d.loss_db = knife_edge_loss_db(best->v);
  d.excess_m = std::hypot(best->d1, best->h) + std::hypot(best->d2, best->h) - best->d1 - best->d2;
  return d;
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
