// Link budget: transmit power, antenna gains, path loss, noise figure and
// bandwidth -> received power, noise per resource element and SNR.
#pragma once

#include <cstddef>

#include "nr5g/radio/numerology.hpp"

namespace nr5g::radio {

inline constexpr double kThermalNoiseDbmPerHz = -174.0;  // kT at 290 K

struct LinkBudget {
  double tx_power_dbm = 46.0;  // total over the carrier (here the PRS bandwidth)
  double tx_antenna_gain_dbi = 15.0;
  double rx_antenna_gain_dbi = 0.0;
  double noise_figure_db = 7.0;
  double other_losses_db = 0.0;  // cables, body, implementation margin
};

struct LinkResult {
  double rx_power_dbm;      // total received signal power over the carrier
  double noise_power_dbm;   // thermal noise + NF over the carrier
  double noise_per_re_dbm;  // over one subcarrier
  double snr_re_db;         // per RE (EPRE / N per RE) - equals the wideband SNR
  double snr_out_db;        // after coherent combining over n_re PRS REs
};

/// Thermal noise −174 dBm/Hz + 10·log10(B) + NF.
double noise_power_dbm(double bandwidth_hz, double noise_figure_db);

/// The transmit power is spread evenly over the carrier's subcarriers (constant
/// EPRE; PRS REs are not power-boosted), so SNR per RE equals the wideband SNR.
/// `extra_loss_db` adds shadowing or NLoS loss to the path loss.
LinkResult evaluate_link(const LinkBudget& lb, double path_loss_db, const Numerology& num, std::size_t n_prs_re,
                         double extra_loss_db = 0.0);

double db_to_linear(double db);
double linear_to_db(double x);

}  // namespace nr5g::radio
