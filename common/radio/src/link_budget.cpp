#include "nr5g/radio/link_budget.hpp"

#include <cmath>

namespace nr5g::radio {

double db_to_linear(double db) { return std::pow(10.0, 0.1 * db); }
double linear_to_db(double x) { return 10.0 * std::log10(x); }

double noise_power_dbm(double bandwidth_hz, double noise_figure_db) {
  return kThermalNoiseDbmPerHz + 10.0 * std::log10(bandwidth_hz) + noise_figure_db;
}

LinkResult evaluate_link(const LinkBudget& lb, double path_loss_db, const Numerology& num, std::size_t n_prs_re,
                         double extra_loss_db) {
  LinkResult r{};
  r.rx_power_dbm = lb.tx_power_dbm + lb.tx_antenna_gain_dbi + lb.rx_antenna_gain_dbi - lb.other_losses_db -
                   path_loss_db - extra_loss_db;
  r.noise_power_dbm = noise_power_dbm(num.bandwidth_hz(), lb.noise_figure_db);
  r.noise_per_re_dbm = noise_power_dbm(num.scs_hz(), lb.noise_figure_db);
  r.snr_re_db = r.rx_power_dbm - r.noise_power_dbm;
  r.snr_out_db = r.snr_re_db + linear_to_db(static_cast<double>(n_prs_re));
  return r;
}

}  // namespace nr5g::radio
