#include "nr5g/radio/path_loss.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "nr5g/radio/numerology.hpp"

namespace nr5g::radio {
namespace {

double d3d(double d2d_m, double h_bs_m, double h_ut_m) { return std::hypot(d2d_m, h_bs_m - h_ut_m); }
double ghz(double carrier_hz) { return carrier_hz * 1e-9; }

}  // namespace

double uma_los_eq13_db(double d3d_m, double carrier_hz) {
  return 28.0 + 22.0 * std::log10(std::max(d3d_m, 1.0)) + 20.0 * std::log10(ghz(carrier_hz));
}

double uma_los_db(double d2d_m, double h_bs_m, double h_ut_m, double carrier_hz) {
  const double h_ut = std::clamp(h_ut_m, 1.5, 22.5);
  const double d2 = std::max(d2d_m, 10.0);
  const double d = d3d(d2, h_bs_m, h_ut);
  const double fc = ghz(carrier_hz);
  // hE = 1 m: C(d2D, hUT) = 0 for hUT < 13 m (TR 38.901 Note 1 of Table 7.4.1-1).
  const double d_bp = 4.0 * (h_bs_m - 1.0) * (h_ut - 1.0) * carrier_hz / kSpeedOfLight_mps;
  if (d2 <= d_bp) return 28.0 + 22.0 * std::log10(d) + 20.0 * std::log10(fc);
  return 28.0 + 40.0 * std::log10(d) + 20.0 * std::log10(fc) -
         9.0 * std::log10(d_bp * d_bp + (h_bs_m - h_ut) * (h_bs_m - h_ut));
}

double uma_nlos_db(double d2d_m, double h_bs_m, double h_ut_m, double carrier_hz) {
  const double h_ut = std::clamp(h_ut_m, 1.5, 22.5);
  const double d = d3d(std::max(d2d_m, 10.0), h_bs_m, h_ut);
  const double pl_nlos = 13.54 + 39.08 * std::log10(d) + 20.0 * std::log10(ghz(carrier_hz)) - 0.6 * (h_ut - 1.5);
  return std::max(uma_los_db(d2d_m, h_bs_m, h_ut_m, carrier_hz), pl_nlos);
}

double uma_los_probability(double d2d_m) {
  if (d2d_m <= 18.0) return 1.0;
  return 18.0 / d2d_m + std::exp(-d2d_m / 63.0) * (1.0 - 18.0 / d2d_m);
}

double rma_los_db(double d2d_m, double h_bs_m, double h_ut_m, double carrier_hz, const RmaEnvironment& env) {
  const double h_ut = std::clamp(h_ut_m, 1.0, 10.0);
  const double h_bs = std::clamp(h_bs_m, 10.0, 150.0);
  const double d2 = std::max(d2d_m, 10.0);
  const double fc = ghz(carrier_hz);
  const double h = env.building_height_m;
  const double hp = std::pow(h, 1.72);
  auto pl1 = [&](double d) {
    return 20.0 * std::log10(40.0 * M_PI * d * fc / 3.0) + std::min(0.03 * hp, 10.0) * std::log10(d) -
           std::min(0.044 * hp, 14.77) + 0.002 * std::log10(h) * d;
  };
  const double d_bp = 2.0 * M_PI * h_bs * h_ut * carrier_hz / kSpeedOfLight_mps;
  const double d = d3d(d2, h_bs, h_ut);
  if (d2 <= d_bp) return pl1(d);
  return pl1(d_bp) + 40.0 * std::log10(d / d_bp);
}

double rma_nlos_db(double d2d_m, double h_bs_m, double h_ut_m, double carrier_hz, const RmaEnvironment& env) {
  const double h_ut = std::clamp(h_ut_m, 1.0, 10.0);
  const double h_bs = std::clamp(h_bs_m, 10.0, 150.0);
  const double d = d3d(std::max(d2d_m, 10.0), h_bs, h_ut);
  const double h = env.building_height_m, w = env.street_width_m;
  const double lg = std::log10(11.75 * h_ut);
  const double pl_nlos = 161.04 - 7.1 * std::log10(w) + 7.5 * std::log10(h) -
                         (24.37 - 3.7 * (h / h_bs) * (h / h_bs)) * std::log10(h_bs) +
                         (43.42 - 3.1 * std::log10(h_bs)) * (std::log10(d) - 3.0) + 20.0 * std::log10(ghz(carrier_hz)) -
                         (3.2 * lg * lg - 4.97);
  return std::max(rma_los_db(d2d_m, h_bs_m, h_ut_m, carrier_hz, env), pl_nlos);
}

double rma_los_probability(double d2d_m) {
  if (d2d_m <= 10.0) return 1.0;
  return std::exp(-(d2d_m - 10.0) / 1000.0);
}

PathLossModel path_loss_model_from_string(const std::string& name) {
  if (name == "eq13") return PathLossModel::Eq13;
  if (name == "uma_los") return PathLossModel::UmaLos;
  if (name == "uma_nlos") return PathLossModel::UmaNlos;
  if (name == "rma_los") return PathLossModel::RmaLos;
  if (name == "rma_nlos") return PathLossModel::RmaNlos;
  throw std::invalid_argument("unknown path-loss model '" + name + "' (eq13, uma_los, uma_nlos, rma_los, rma_nlos)");
}

const char* to_string(PathLossModel m) {
  switch (m) {
    case PathLossModel::Eq13:
      return "eq13";
    case PathLossModel::UmaLos:
      return "uma_los";
    case PathLossModel::UmaNlos:
      return "uma_nlos";
    case PathLossModel::RmaLos:
      return "rma_los";
    case PathLossModel::RmaNlos:
      return "rma_nlos";
  }
  return "?";
}

double path_loss_db(PathLossModel m, double d2d_m, double h_bs_m, double h_ut_m, double carrier_hz,
                    const RmaEnvironment& env) {
  switch (m) {
    case PathLossModel::Eq13:
      return uma_los_eq13_db(d3d(d2d_m, h_bs_m, h_ut_m), carrier_hz);
    case PathLossModel::UmaLos:
      return uma_los_db(d2d_m, h_bs_m, h_ut_m, carrier_hz);
    case PathLossModel::UmaNlos:
      return uma_nlos_db(d2d_m, h_bs_m, h_ut_m, carrier_hz);
    case PathLossModel::RmaLos:
      return rma_los_db(d2d_m, h_bs_m, h_ut_m, carrier_hz, env);
    case PathLossModel::RmaNlos:
      return rma_nlos_db(d2d_m, h_bs_m, h_ut_m, carrier_hz, env);
  }
  return 0.0;
}

double shadow_sigma_db(PathLossModel m, double d2d_m, double h_bs_m, double h_ut_m, double carrier_hz) {
  switch (m) {
    case PathLossModel::Eq13:
    case PathLossModel::UmaLos:
      return 4.0;
    case PathLossModel::UmaNlos:
      return 6.0;
    case PathLossModel::RmaLos: {
      const double h_ut = std::clamp(h_ut_m, 1.0, 10.0);
      const double h_bs = std::clamp(h_bs_m, 10.0, 150.0);
      const double d_bp = 2.0 * M_PI * h_bs * h_ut * carrier_hz / kSpeedOfLight_mps;
      return d2d_m <= d_bp ? 4.0 : 6.0;
    }
    case PathLossModel::RmaNlos:
      return 8.0;
  }
  return 0.0;
}

double shadow_correlation_m(PathLossModel m) {
  switch (m) {
    case PathLossModel::Eq13:
    case PathLossModel::UmaLos:
    case PathLossModel::RmaLos:
      return 37.0;
    case PathLossModel::UmaNlos:
      return 50.0;
    case PathLossModel::RmaNlos:
      return 120.0;
  }
  return 37.0;
}

}  // namespace nr5g::radio
