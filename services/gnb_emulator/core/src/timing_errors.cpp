#include "nr5g/gnb_emulator/timing_errors.hpp"

#include <cmath>

#include <Eigen/Cholesky>

namespace nr5g::gnb_emulator {
namespace {

/// ∫0^T e^{-k s} ds.
double integral_exp(double k, double t) { return k * t < 1e-12 ? t : -std::expm1(-k * t) / k; }

}  // namespace

TimingConfig parse_timing(const config::Node& c) {
  TimingConfig t;
  const config::Node u = c.child_or_empty("ue_clock");
  t.ue_clock.offset_sigma_ns = u.number("offset_sigma_ns", 0.0, 1e4, t.ue_clock.offset_sigma_ns, "ns");
  t.ue_clock.frequency_sigma_ppb = u.number("frequency_sigma_ppb", 0.0, 1e4, t.ue_clock.frequency_sigma_ppb, "ppb");
  t.ue_clock.frequency_time_constant_s =
      u.number("frequency_time_constant_s", 0.01, 1e5, t.ue_clock.frequency_time_constant_s, "s");
  t.ue_clock.tracking_time_constant_s =
      u.number("tracking_time_constant_s", 0.01, 1e5, t.ue_clock.tracking_time_constant_s, "s");
  u.check_unknown();

  const config::Node g = c.child_or_empty("teg");
  t.gnb_tx_teg_sigma_ns = g.number("gnb_tx_sigma_ns", 0.0, 1000.0, t.gnb_tx_teg_sigma_ns, "ns");
  t.ue_rx_teg_sigma_ns = g.number("ue_rx_sigma_ns", 0.0, 1000.0, t.ue_rx_teg_sigma_ns, "ns");
  g.check_unknown();

  t.slot_geometry =
      c.pick("slot_geometry", {{"epoch", SlotGeometry::Epoch}, {"slot", SlotGeometry::Slot}}, t.slot_geometry);

  const config::Node s = c.child_or_empty("survey_error");
  t.survey_horizontal_sigma_m = s.number("horizontal_sigma_m", 0.0, 1000.0, t.survey_horizontal_sigma_m, "m");
  t.survey_vertical_sigma_m = s.number("vertical_sigma_m", 0.0, 1000.0, t.survey_vertical_sigma_m, "m");
  s.check_unknown();
  return t;
}

PruTruthConfig parse_pru_truth(const config::Node& c) {
  PruTruthConfig t;
  const config::Node p = c.child_or_empty("pru");
  const config::Node s = p.child_or_empty("survey_error");
  t.survey_horizontal_sigma_m = s.number("horizontal_sigma_m", 0.0, 100.0, t.survey_horizontal_sigma_m, "m");
  t.survey_vertical_sigma_m = s.number("vertical_sigma_m", 0.0, 100.0, t.survey_vertical_sigma_m, "m");
  s.check_unknown();
  t.rx_teg_sigma_ns = p.number("rx_teg_sigma_ns", 0.0, 1000.0, t.rx_teg_sigma_ns, "ns");
  p.check_unknown();
  return t;
}

UeClock::UeClock(const UeClockConfig& cfg, uint64_t seed) : cfg_(cfg), rng_(seed) {
  std::normal_distribution<double> n01(0.0, 1.0);
  b0_s_ = 1e-9 * cfg_.offset_sigma_ns * n01(rng_);
  // Start in the stationary distribution of (x, f).
  if (cfg_.frequency_sigma_ppb > 0.0)
    x_ = Eigen::LLT<Eigen::Matrix2d>(stationary_covariance(cfg_)).matrixL() * Eigen::Vector2d(n01(rng_), n01(rng_));
}

Eigen::Matrix2d UeClock::stationary_covariance(const UeClockConfig& cfg) {
  const double sf = 1e-9 * cfg.frequency_sigma_ppb;
  const double a = 1.0 / cfg.tracking_time_constant_s, c = 1.0 / cfg.frequency_time_constant_s;
  Eigen::Matrix2d p;
  p << sf * sf / (a * (a + c)), sf * sf / (a + c), sf * sf / (a + c), sf * sf;
  return p;
}

UeClock::Transition UeClock::transition(const UeClockConfig& cfg, double dt) {
  const double sf = 1e-9 * cfg.frequency_sigma_ppb;
  double a = 1.0 / cfg.tracking_time_constant_s, c = 1.0 / cfg.frequency_time_constant_s;
  if (std::abs(a - c) < 1e-9 * a) c *= 1.0 + 1e-6;  // the closed forms below divide by a − c
  // Φ(dt) = [[e^{-a dt}, g], [0, e^{-c dt}]],  g = (e^{-c dt} − e^{-a dt})/(a − c);
  // Q = q∫Φ(s)[0 1]ᵀ[0 1]Φ(s)ᵀ ds with q = 2σ_f²c.
  const double ea = std::exp(-a * dt), ec = std::exp(-c * dt);
  const double g = (ec - ea) / (a - c);
  Transition t;
  t.phi << ea, g, 0.0, ec;
  const double q = 2.0 * sf * sf * c;
  const double i2c = integral_exp(2.0 * c, dt), iac = integral_exp(a + c, dt), i2a = integral_exp(2.0 * a, dt);
  t.q(0, 0) = q / ((a - c) * (a - c)) * (i2c - 2.0 * iac + i2a);
  t.q(0, 1) = t.q(1, 0) = q / (a - c) * (i2c - iac);
  t.q(1, 1) = q * i2c;
  return t;
}

double UeClock::stationary_sigma_s(const UeClockConfig& cfg) {
  const double sf = 1e-9 * cfg.frequency_sigma_ppb;
  const double tb = cfg.tracking_time_constant_s, tf = cfg.frequency_time_constant_s;
  return sf * tb * std::sqrt(tf / (tb + tf));
}

void UeClock::advance(int64_t stamp_ns) {
  if (last_ns_ == INT64_MIN || stamp_ns <= last_ns_) {
    if (last_ns_ == INT64_MIN) last_ns_ = stamp_ns;
    return;
  }
  const double dt = 1e-9 * static_cast<double>(stamp_ns - last_ns_);
  last_ns_ = stamp_ns;
  if (cfg_.frequency_sigma_ppb <= 0.0) return;
  const Transition t = transition(cfg_, dt);
  const Eigen::Matrix2d& phi = t.phi;
  const Eigen::Matrix2d& qd = t.q;
  std::normal_distribution<double> n01(0.0, 1.0);
  const Eigen::LLT<Eigen::Matrix2d> llt(qd);
  const Eigen::Vector2d w = llt.info() == Eigen::Success
                                ? Eigen::Vector2d(llt.matrixL() * Eigen::Vector2d(n01(rng_), n01(rng_)))
                                : Eigen::Vector2d(std::sqrt(std::max(qd(0, 0), 0.0)) * n01(rng_), 0.0);
  x_ = phi * x_ + w;
}

double UeClock::offset_s(int64_t stamp_ns) const {
  const double dt = last_ns_ == INT64_MIN ? 0.0 : 1e-9 * static_cast<double>(stamp_ns - last_ns_);
  return b0_s_ + x_[0] + x_[1] * dt;
}

std::vector<radio::CellConfig> surveyed_cells(const std::vector<radio::CellConfig>& truth, const TimingConfig& timing,
                                              uint64_t seed) {
  std::vector<radio::CellConfig> out = truth;
  if (timing.survey_horizontal_sigma_m <= 0.0 && timing.survey_vertical_sigma_m <= 0.0) return out;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (radio::CellConfig& c : out) {
    c.p_GinW.x() += timing.survey_horizontal_sigma_m * n01(rng);
    c.p_GinW.y() += timing.survey_horizontal_sigma_m * n01(rng);
    c.p_GinW.z() += timing.survey_vertical_sigma_m * n01(rng);
  }
  return out;
}

}  // namespace nr5g::gnb_emulator
