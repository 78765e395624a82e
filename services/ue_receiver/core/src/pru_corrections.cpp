#include "nr5g/ue_receiver/pru_corrections.hpp"

#include <cmath>

#include "nr5g/ue_receiver/ue_receiver.hpp"

namespace nr5g::ue_receiver {

PruCorrectionConfig parse_pru_corrections(const config::Node& u, bool tdoa) {
  PruCorrectionConfig c;
  const config::Node p = u.child_or_empty("pru_corrections");
  c.enabled = p.flag("enabled", c.enabled);
  c.max_age_ns =
      static_cast<int64_t>(1e6 * p.number("max_age_ms", 1.0, 1e6, static_cast<double>(c.max_age_ns) / 1e6, "ms"));
  c.max_future_ns =
      static_cast<int64_t>(1e6 * p.number("max_future_ms", 0.0, 1e5, static_cast<double>(c.max_future_ns) / 1e6, "ms"));
  c.age_sigma_m_per_sqrt_s = p.number("age_sigma_m_per_sqrt_s", 0.0, 100.0, c.age_sigma_m_per_sqrt_s, "m/sqrt(s)");
  c.decorrelation_sigma_m = p.number("decorrelation_sigma_m", 0.0, 100.0, c.decorrelation_sigma_m, "m");
  c.decorrelation_sigma_per_100m =
      p.number("decorrelation_sigma_per_100m", 0.0, 100.0, c.decorrelation_sigma_per_100m, "m per 100 m");
  c.max_correction_m = p.number("max_correction_m", 0.1, 1e4, c.max_correction_m, "m");
  p.check_unknown();
  if (c.enabled && !tdoa)
    throw config::ConfigError(p.where("enabled") +
                              ": PRU corrections are relative (up to a term common to every gNB) and need "
                              "ue_receiver.multilateration.mode: tdoa (docs/radio.md, \"The PRU\")");
  return c;
}

const char* to_string(PruRefusal r) {
  switch (r) {
    case PruRefusal::None:
      return "none";
    case PruRefusal::NonFinite:
      return "non_finite";
    case PruRefusal::BadSigma:
      return "bad_sigma";
    case PruRefusal::UnknownGnb:
      return "unknown_gnb";
    case PruRefusal::Future:
      return "future";
    case PruRefusal::Stale:
      return "stale";
    case PruRefusal::TooLarge:
      return "too_large";
    case PruRefusal::Count:
      break;
  }
  return "?";
}

std::vector<PruCorrectionTable::Refused> PruCorrectionTable::update(const radio::PruCorrections& set, int64_t now_ns,
                                                                    const std::function<bool(uint32_t)>& known) {
  std::vector<Refused> out;
  if (!set.p_surveyed.allFinite()) {
    out.push_back({0, refuse(PruRefusal::NonFinite)});
    return out;
  }
  p_pru_ = set.p_surveyed;
  for (const radio::GnbCorrection& g : set.gnbs) {
    PruRefusal why = PruRefusal::None;
    if (!std::isfinite(g.correction_m) || !std::isfinite(g.sigma_m))
      why = PruRefusal::NonFinite;
    else if (!(g.sigma_m > 0.0))
      why = PruRefusal::BadSigma;
    else if (known && !known(g.gnb_id))
      why = PruRefusal::UnknownGnb;
    else if (g.stamp_ns < 0 || (now_ns >= 0 && g.stamp_ns > now_ns + cfg_.max_future_ns))
      why = PruRefusal::Future;
    else if (std::abs(g.correction_m) > cfg_.max_correction_m)
      why = PruRefusal::TooLarge;
    if (why != PruRefusal::None) {
      out.push_back({g.gnb_id, refuse(why)});
      continue;
    }
    auto it = gnbs_.find(g.gnb_id);
    if (it == gnbs_.end() || g.stamp_ns >= it->second.stamp_ns) gnbs_[g.gnb_id] = g;
  }
  return out;
}

double PruCorrectionTable::decorrelation_sigma_m(double d_m) const {
  return std::hypot(cfg_.decorrelation_sigma_m, cfg_.decorrelation_sigma_per_100m * d_m / 100.0);
}

PruRefusal PruCorrectionTable::apply(RangeResult& r, int64_t now_ns, const Eigen::Vector3d& p_ue) {
  if (r.reason != RejectReason::None || !std::isfinite(r.range_m)) return PruRefusal::None;
  const auto it = gnbs_.find(r.gnb_id);
  if (it == gnbs_.end()) return PruRefusal::None;
  const radio::GnbCorrection& c = it->second;
  const int64_t age_ns = now_ns - c.stamp_ns;
  if (age_ns > cfg_.max_age_ns) return refuse(PruRefusal::Stale);
  if (age_ns < -cfg_.max_future_ns) return refuse(PruRefusal::Future);
  const double age_s = std::max(0.0, 1e-9 * static_cast<double>(age_ns));
  const double dec = decorrelation_sigma_m((p_ue - p_pru_).norm());
  const double var = r.sigma_m * r.sigma_m + c.sigma_m * c.sigma_m +
                     cfg_.age_sigma_m_per_sqrt_s * cfg_.age_sigma_m_per_sqrt_s * age_s + dec * dec;
  r.range_m -= c.correction_m;
  r.sigma_m = std::sqrt(var);
  r.pru_corrected = true;
  r.pru_correction_m = c.correction_m;
  ++applied_;
  return PruRefusal::None;
}

}  // namespace nr5g::ue_receiver
