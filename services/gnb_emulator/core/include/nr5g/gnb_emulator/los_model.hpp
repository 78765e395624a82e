// The LoS state of a gNB-UE link in the emulator's TR 38.901 world
// (docs/radio.md, "A TR 38.901 world"): geometric blockers (the barn) and the
// spatially consistent random LoS state of TR 38.901 §7.6.3.3 - a spatially
// correlated uniform variable per link compared with Pr_LoS(d2D) of Table
// 7.4.2-1.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "nr5g/gnb_emulator/shadow_field.hpp"
#include "nr5g/radio/large_scale.hpp"

namespace nr5g::gnb_emulator {

/// An axis-aligned box in W that blocks the direct path (a building: the
/// barn). The bottom is far below the ground; the top is height_m.
struct Blocker {
  double x_lo_m = 0, x_hi_m = 0, y_lo_m = 0, y_hi_m = 0;
  double z_lo_m = -1e4, z_hi_m = 0;
};

/// True when the closed segment a→b meets the closed box (also when a or b is
/// inside it: an antenna inside the barn is NLoS to every gNB).
bool segment_hits_box(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Blocker& box);

/// ITU-R P.526-15 eq. 31, the single knife-edge loss J(v) in dB for the
/// Fresnel-Kirchhoff parameter v (0 for v <= −0.78).
double knife_edge_loss_db(double v);

/// The least-loss path diffracted by one edge of a box the segment a→b
/// crosses (a outside it): over the roof, or round either vertical side. The
/// edge is taken where it obstructs most (the box face nearer the UE for the
/// roof, the worst corner for a side); loss J(v) with
/// v = h·sqrt(2(d1 + d2)/(λ d1 d2)) and excess path
/// sqrt(d1² + h²) + sqrt(d2² + h²) − d1 − d2.
struct Diffraction {
  double loss_db = 0.0;
  double excess_m = 0.0;
};
Diffraction knife_edge(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Blocker& box, double wavelength_m);

/// The spatially consistent LoS state of one link (one gNB, the UE moving):
/// u(x, y) = Φ(g(x, y)) with g a unit-variance Gaussian field with the
/// exponential correlation exp(−d/d_co) (the sum of sinusoids of ShadowField),
/// so u is uniform in [0, 1] at every point and correlated over d_co; the link
/// is LoS where u < Pr_LoS(d2D).
class LosStateField {
 public:
  LosStateField() = default;
  LosStateField(radio::Environment env, double correlation_m, int n_sinusoids, uint64_t seed);
  double uniform_at(double x_m, double y_m) const;
  bool los(double x_m, double y_m, double d2d_m) const;

 private:
  radio::Environment env_ = radio::Environment::Rma;
  ShadowField g_;
};

}  // namespace nr5g::gnb_emulator
