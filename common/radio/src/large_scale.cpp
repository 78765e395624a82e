#include "nr5g/radio/large_scale.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace nr5g::radio {

Environment environment_from_string(const std::string& name) {
  if (name == "rma") return Environment::Rma;
  if (name == "uma") return Environment::Uma;
  throw std::invalid_argument("unknown TR 38.901 environment '" + name + "' (rma, uma)");
}

const char* to_string(Environment e) { return e == Environment::Rma ? "rma" : "uma"; }

double los_probability(Environment e, double d2d_m) {
  return e == Environment::Rma ? rma_los_probability(d2d_m) : uma_los_probability(d2d_m);
}

double los_state_correlation_m(Environment e) { return e == Environment::Rma ? 60.0 : 50.0; }

LogNormalStats delay_spread_stats(Environment e, bool los, double carrier_hz) {
  if (e == Environment::Rma) return los ? LogNormalStats{-7.49, 0.55, 50.0} : LogNormalStats{-7.43, 0.48, 36.0};
  const double lg_fc = std::log10(std::max(carrier_hz * 1e-9, 6.0));
  return los ? LogNormalStats{-6.955 - 0.0963 * lg_fc, 0.66, 30.0} : LogNormalStats{-6.28 - 0.204 * lg_fc, 0.39, 40.0};
}

KFactorStats k_factor_stats(Environment e) {
  return e == Environment::Rma ? KFactorStats{7.0, 4.0, 40.0} : KFactorStats{9.0, 3.5, 12.0};
}

PathLossModel los_path_loss_model(Environment e) {
  return e == Environment::Rma ? PathLossModel::RmaLos : PathLossModel::UmaLos;
}

PathLossModel nlos_path_loss_model(Environment e) {
  return e == Environment::Rma ? PathLossModel::RmaNlos : PathLossModel::UmaNlos;
}

}  // namespace nr5g::radio
