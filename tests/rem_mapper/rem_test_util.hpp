// Shared fixtures of the rem_mapper tests: the smoke scenario's radio, small
// areas, the gnb_emulator's RSSI formula (written out independently of the
// map's), and a correlated shadowing field with an exponential covariance.
#pragma once

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "nr5g/common/scenario.hpp"
#include "nr5g/radio/link_budget.hpp"
#include "nr5g/radio/path_loss.hpp"
#include "nr5g/radio/prs.hpp"
#include "nr5g/rem_mapper/rem_mapper.hpp"

namespace nr5g::rem_mapper::test {

inline config::Node smoke_root() {
  return load_scenario(std::string(NR5G_SCENARIO_DIR) + "/smoke.yaml", "default").root;
}

struct Scene {
  RemConfig cfg;
  radio::RadioConfig radio;
  std::vector<radio::CellConfig> cells;
};

/// The smoke scenario's radio; area [-100, 100]^2 at 5 m, 16-cell tiles.
inline Scene small_setup() {
  Scene s;
  const config::Node root = smoke_root();
  s.radio = radio::parse_radio(root);
  s.cells = radio::parse_cells(root, s.radio);
  s.cfg = parse_rem_config(root);
  s.cfg.area_auto = false;
  s.cfg.area_m[0] = -100;
  s.cfg.area_m[1] = 100;
  s.cfg.area_m[2] = -100;
  s.cfg.area_m[3] = 100;
  s.cfg.tile_cells = 16;
  return s;
}

/// gnb_emulator's RSSI without the random parts (gnb_emulator.cpp): the
/// link budget, the path loss at the antenna, all taps, plus the noise.
inline double emulator_rssi_dbm(const Scene& s, const radio::CellConfig& c, double x, double y, double h_ut,
                                double extra_loss_db = 0.0) {
  radio::LinkBudget lb = s.radio.link;
  lb.tx_power_dbm = c.tx_power_dbm;
  lb.tx_antenna_gain_dbi = c.antenna_gain_dbi;
  const double d2d = std::hypot(x - c.p_GinW.x(), y - c.p_GinW.y());
  const double pl =
      radio::path_loss_db(s.cfg.path_loss, d2d, c.p_GinW.z(), h_ut, s.radio.numerology.carrier_hz, s.cfg.rma);
  const radio::LinkResult link =
      radio::evaluate_link(lb, pl, s.radio.numerology, radio::prs_re_count(s.radio.prs), extra_loss_db);
  return radio::linear_to_db(radio::db_to_linear(link.rx_power_dbm) * s.cfg.tap_power_linear +
                             radio::db_to_linear(link.noise_power_dbm));
}

/// A Gaussian random field with covariance sigma^2 exp(-d / L) (in
/// expectation): random cosines whose wave numbers follow the 2D exponential
/// covariance's spectrum, radial CDF 1 - 1/sqrt(1 + k^2 L^2).
class ShadowField {
 public:
  ShadowField(double sigma_db, double corr_m, int n, uint64_t seed) : a_(sigma_db * std::sqrt(2.0 / n)) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < n; ++i) {
      const double q = u(rng);
      const double k = std::sqrt(1.0 / ((1.0 - q) * (1.0 - q)) - 1.0) / corr_m;
      const double th = 2.0 * M_PI * u(rng);
      kx_.push_back(k * std::cos(th));
      ky_.push_back(k * std::sin(th));
      ph_.push_back(2.0 * M_PI * u(rng));
    }
  }
  double at(double x, double y) const {
    double s = 0.0;
    for (std::size_t i = 0; i < kx_.size(); ++i) s += std::cos(kx_[i] * x + ky_[i] * y + ph_[i]);
    return a_ * s;
  }

 private:
  double a_;
  std::vector<double> kx_, ky_, ph_;
};

}  // namespace nr5g::rem_mapper::test
