#include "nr5g/pru/pru_corrector.hpp"

#include <algorithm>
#include <cmath>

namespace nr5g::pru {
namespace {

ue_receiver::UeReceiverConfig at_survey(ue_receiver::UeReceiverConfig rx, const PruConfig& cfg) {
  rx.initial_position_m = cfg.surveyed_position_m;
  return rx;
}

}  // namespace

const char* to_string(PruReject r) {
  switch (r) {
    case PruReject::None:
      return "none";
    case PruReject::Receiver:
      return "receiver";
    case PruReject::Nlos:
      return "nlos";
    case PruReject::Innovation:
      return "innovation";
    case PruReject::TooFewGnbs:
      return "too_few_gnbs";
    case PruReject::Count:
      break;
  }
  return "?";
}

PruCorrector::PruCorrector(const radio::RadioConfig& radio, const ue_receiver::UeReceiverConfig& rx,
                           const PruConfig& cfg)
    : cfg_(cfg), receiver_(radio, {}, at_survey(rx, cfg)) {}

void PruCorrector::set_cells(const std::vector<radio::CellConfig>& cells) {
  cells_.clear();
  for (const auto& c : cells) cells_[c.gnb_id] = c;
  receiver_.set_cells(cells);
}

PruCorrector::Filter& PruCorrector::filter(uint32_t gnb_id, int64_t stamp_ns) {
  auto it = filters_.find(gnb_id);
  if (it != filters_.end()) return it->second;
  Filter f;
  f.p(0, 0) = cfg_.filter.initial_sigma_m * cfg_.filter.initial_sigma_m;
  f.p(1, 1) = cfg_.filter.drift_sigma_m * cfg_.filter.drift_sigma_m;
  f.stamp_ns = f.time_ns = stamp_ns;
  return filters_.emplace(gnb_id, f).first->second;
}

void PruCorrector::predict(Filter& f, int64_t stamp_ns) const {
  if (stamp_ns <= f.time_ns) return;
  const double dt = 1e-9 * static_cast<double>(stamp_ns - f.time_ns);
  const double phi = std::exp(-dt / cfg_.filter.drift_time_constant_s);
  const double s2 = cfg_.filter.drift_sigma_m * cfg_.filter.drift_sigma_m;
  f.x(1) *= phi;
  f.p(0, 1) *= phi;
  f.p(1, 0) *= phi;
  f.p(1, 1) = phi * phi * f.p(1, 1) + s2 * (1.0 - phi * phi);
  f.time_ns = stamp_ns;
}

PruEpochResult PruCorrector::epoch(int64_t epoch_stamp_ns, const std::vector<radio::PrsObservation>& obs) {
  PruEpochResult out;
  out.stamp_ns = epoch_stamp_ns;
  struct Used {
    std::size_t k;  // index in out.ranges
    double z, r2;   // residual, its measurement variance
    double c, s2;   // predicted correction and its variance
  };
  std::vector<Used> used;
  for (const radio::PrsObservation& o : obs) {
    PruRangeUse u;
    u.gnb_id = o.gnb_id;
    const ue_receiver::RangeResult r = receiver_.measure(o, epoch_stamp_ns);
    u.nlos_score = r.nlos_score;
    if (r.reason != ue_receiver::RejectReason::None) {
      u.reason = PruReject::Receiver;
      u.receiver = r.reason;
      out.ranges.push_back(u);
      continue;
    }
    const auto cell = cells_.find(o.gnb_id);  // measure() refused unknown gNBs
    u.z_m = r.range_m - (cfg_.surveyed_position_m - cell->second.p_GinW).norm();
    if (std::isfinite(r.nlos_score) && r.nlos_score >= cfg_.gate.max_nlos_score) {
      u.reason = PruReject::Nlos;
      out.ranges.push_back(u);
      continue;
    }
    Filter& f = filter(o.gnb_id, r.stamp_ns);
    predict(f, r.stamp_ns);
    const double sigma = std::max(r.sigma_m, cfg_.filter.range_sigma_floor_m);
    used.push_back({out.ranges.size(), u.z_m, sigma * sigma, f.x.sum(), f.p.sum()});
    out.ranges.push_back(u);
  }
  // The PRU's common term κ: a median first (robust to one bad range), the
  // gate on each innovation about it, then the weighted mean of the rest.
  auto common_of = [&](const std::vector<Used>& v) {
    double sw = 0.0, swz = 0.0;
    for (const Used& u : v) {
      const double w = 1.0 / (u.s2 + u.r2);
      sw += w;
      swz += w * (u.z - u.c);
    }
    return std::make_pair(swz / sw, 1.0 / sw);
  };
  auto reject_all = [&](const std::vector<Used>& v) {
    for (const Used& u : v) {
      out.ranges[u.k].reason = PruReject::TooFewGnbs;
      ++rejects_[static_cast<std::size_t>(PruReject::TooFewGnbs)];
    }
  };
  if (static_cast<int>(used.size()) >= cfg_.gate.min_gnbs) {
    std::vector<double> d;
    for (const Used& u : used) d.push_back(u.z - u.c);
    std::sort(d.begin(), d.end());
    const double kappa = 0.5 * (d[(d.size() - 1) / 2] + d[d.size() / 2]);
    std::vector<Used> kept;
    for (const Used& u : used) {
      const double nu = u.z - kappa - u.c;
      out.ranges[u.k].innovation_m = nu;
      if (std::abs(nu) > cfg_.gate.innovation_sigmas * std::sqrt(u.s2 + u.r2)) {
        out.ranges[u.k].reason = PruReject::Innovation;
        ++rejects_[static_cast<std::size_t>(PruReject::Innovation)];
      } else {
        kept.push_back(u);
      }
    }
    if (static_cast<int>(kept.size()) >= cfg_.gate.min_gnbs) {
      const auto [k, var_k] = common_of(kept);
      out.updated = true;
      out.common_m = k;
      for (const Used& u : kept) {
        Filter& f = filters_.at(out.ranges[u.k].gnb_id);
        out.ranges[u.k].innovation_m = u.z - k - u.c;
        // z − κ = c + noise; κ's own variance added (its correlation with z ignored).
        const double r2 = u.r2 + var_k;
        const Eigen::Vector2d h(1.0, 1.0);
        const double s = h.dot(f.p * h) + r2;
        const Eigen::Vector2d gain = f.p * h / s;
        f.x += gain * (u.z - k - u.c);
        const Eigen::Matrix2d ikh = Eigen::Matrix2d::Identity() - gain * h.transpose();
        f.p = ikh * f.p * ikh.transpose() + gain * r2 * gain.transpose();  // Joseph form
        f.stamp_ns = f.time_ns;
        ++f.epochs;
      }
    } else {
      reject_all(kept);
    }
  } else {
    reject_all(used);
  }
  for (const PruRangeUse& u : out.ranges)
    if (u.reason == PruReject::Receiver || u.reason == PruReject::Nlos) ++rejects_[static_cast<std::size_t>(u.reason)];
  out.corrections = corrections(epoch_stamp_ns);
  return out;
}

radio::PruCorrections PruCorrector::corrections(int64_t stamp_ns) const {
  radio::PruCorrections c;
  c.pru_id = cfg_.id;
  c.stamp_ns = stamp_ns;
  c.p_surveyed = cfg_.surveyed_position_m;
  for (const auto& [id, f] : filters_) {
    if (f.epochs == 0) continue;  // never updated: no correction
    c.gnbs.push_back({id, f.x.sum(), std::sqrt(f.p.sum()), f.stamp_ns, f.epochs});
  }
  return c;
}

}  // namespace nr5g::pru
