#include "nr5g/robot_sim/terrain.hpp"

#include <cmath>

namespace nr5g::sim {

namespace {
constexpr double kDegToRad = M_PI / 180.0;
}

Terrain::Terrain(const WorldConfig& world) {
  if (!world.terrain_enabled) return;
  for (const TerrainWave& w : world.terrain_waves) {
    const double k = 2.0 * M_PI / w.wavelength_m;
    const double d = w.direction_deg * kDegToRad;
    waves_.push_back({w.amplitude_m, Eigen::Vector2d(k * std::cos(d), k * std::sin(d)), w.phase_deg * kDegToRad});
  }
  if (world.terrain_zero_at_origin) offset_m_ = height(0.0, 0.0);
}

double Terrain::height(double x, double y) const {
  double h = -offset_m_;
  for (const Wave& w : waves_) h += w.amplitude_m * std::sin(w.k.x() * x + w.k.y() * y + w.phase_rad);
  return h;
}

Eigen::Vector2d Terrain::gradient(double x, double y) const {
  Eigen::Vector2d g = Eigen::Vector2d::Zero();
  for (const Wave& w : waves_) g += w.amplitude_m * std::cos(w.k.x() * x + w.k.y() * y + w.phase_rad) * w.k;
  return g;
}

Eigen::Matrix2d Terrain::hessian(double x, double y) const {
  Eigen::Matrix2d h = Eigen::Matrix2d::Zero();
  for (const Wave& w : waves_)
    h -= w.amplitude_m * std::sin(w.k.x() * x + w.k.y() * y + w.phase_rad) * (w.k * w.k.transpose());
  return h;
}

double Terrain::max_slope() const {
  double s = 0.0;
  for (const Wave& w : waves_) s += w.amplitude_m * w.k.norm();
  return s;
}

}  // namespace nr5g::sim
