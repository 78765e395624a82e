#include "nr5g/ue_receiver/ue_receiver.hpp"

#include <algorithm>
#include <cmath>

namespace nr5g::ue_receiver {

const char* to_string(RejectReason r) {
  switch (r) {
    case RejectReason::None:
      return "none";
    case RejectReason::NonFinite:
      return "non_finite";
    case RejectReason::Stale:
      return "stale";
    case RejectReason::Duplicate:
      return "duplicate";
    case RejectReason::Future:
      return "future";
    case RejectReason::UnknownGnb:
      return "unknown_gnb";
    case RejectReason::BadLayout:
      return "bad_layout";
    case RejectReason::LowSnr:
      return "low_snr";
    case RejectReason::TooFewGnbs:
      return "too_few_gnbs";
    case RejectReason::SolverFailed:
      return "solver_failed";
    case RejectReason::EpochMismatch:
      return "epoch_mismatch";
    case RejectReason::Count:
      break;
  }
  return "?";
}

UeReceiver::UeReceiver(radio::RadioConfig radio, std::vector<radio::CellConfig> cells, UeReceiverConfig cfg)
    : radio_(std::move(radio)), cfg_(cfg), toa_(radio_, cfg_.toa), rng_(cfg_.seed) {
  set_cells(std::move(cells));
}

void UeReceiver::set_cells(std::vector<radio::CellConfig> cells) {
  cells_.clear();
  refs_.clear();
  for (const radio::CellConfig& c : cells) cells_[c.gnb_id] = c;
}

RangeResult UeReceiver::reject(RangeResult r, RejectReason why) {
  r.reason = why;
  ++rejects_[static_cast<std::size_t>(why)];
  return r;
}

const std::vector<radio::PrsRe>& UeReceiver::reference(const radio::CellConfig& cell, uint32_t slot) {
  auto key = std::make_pair(cell.gnb_id, slot);
  auto it = refs_.find(key);
  if (it == refs_.end()) it = refs_.emplace(key, radio::prs_resource_elements(radio_.prs, cell.n_id, slot)).first;
  return it->second;
}

Eigen::Vector3d UeReceiver::centre() const { return last_fix_ ? *last_fix_ : cfg_.initial_position_m; }

RangeResult UeReceiver::measure(const radio::PrsObservation& obs, int64_t now_ns) {
  RangeResult r;
  r.gnb_id = obs.gnb_id;
  r.stamp_ns = obs.stamp_ns;
  r.rssi_dbm = obs.rssi_dbm;
  const auto cell_it = cells_.find(obs.gnb_id);
  if (cell_it == cells_.end()) return reject(r, RejectReason::UnknownGnb);
  const radio::CellConfig& cell = cell_it->second;

  bool finite = std::isfinite(obs.rssi_dbm);
  if (obs.kind == radio::ObservationKind::Measurement) {
    finite = finite && std::isfinite(obs.toa_s) && std::isfinite(obs.toa_sigma_s) && obs.toa_sigma_s > 0.0;
  } else {
    for (const auto& y : obs.res)
      if (!std::isfinite(y.real()) || !std::isfinite(y.imag())) {
        finite = false;
        break;
      }
  }
  if (!finite) return reject(r, RejectReason::NonFinite);
  if (obs.stamp_ns > now_ns + cfg_.max_future_ns) return reject(r, RejectReason::Future);
  if (now_ns - obs.stamp_ns > cfg_.max_age_ns) return reject(r, RejectReason::Stale);
  const auto last = last_stamp_ns_.find(obs.gnb_id);
  if (last != last_stamp_ns_.end() && obs.stamp_ns <= last->second) return reject(r, RejectReason::Duplicate);
  if (obs.kind == radio::ObservationKind::Waveform && obs.res.size() != radio::prs_re_count(radio_.prs))
    return reject(r, RejectReason::BadLayout);
  last_stamp_ns_[obs.gnb_id] = obs.stamp_ns;

  const double c = radio::kSpeedOfLight_mps;
  if (obs.kind == radio::ObservationKind::Measurement) {
    // Measurement-level mode: the ToA was drawn with the bound's σ; the
    // paper's whole-sample estimator is emulated by quantising it.
    double toa = obs.toa_s, sigma = c * obs.toa_sigma_s;
    r.range_crlb_m = sigma;
    r.snr_out_db = std::numeric_limits<double>::quiet_NaN();
    if (cfg_.toa.method == ToaMethod::WholeSamplePeak) {
      const double ts = toa_.sample_period_s();
      toa = std::round(toa / ts) * ts;
      sigma = std::sqrt(sigma * sigma + c * c * ts * ts / 12.0);
    }
    r.toa_s = toa;
    r.range_m = c * toa;
    r.sigma_m = std::max(sigma, cfg_.toa.range_sigma_floor_m);
    return r;
  }

  const double expected_s = ((centre() - cell.p_GinW).norm() + last_clock_bias_m_) / c;
  const ToaEstimate e = toa_.estimate(obs.res, reference(cell, obs.slot), expected_s);
  r.snr_out_db = e.snr_out_db;
  r.range_crlb_m = e.range_crlb_m;
  if (!e.ok) return reject(r, RejectReason::LowSnr);
  r.toa_s = e.toa_s;
  r.range_m = c * e.toa_s;
  r.sigma_m = e.range_sigma_m;
  r.evidence = e.evidence;
  r.nlos_score = nlos_score(e.evidence, e.snr_out_db, cfg_.nlos);
  r.nlos_flag = std::isfinite(r.nlos_score) && r.nlos_score >= cfg_.nlos.flag_threshold;
  return r;
}

FixResult UeReceiver::solve(int64_t epoch_stamp_ns, std::vector<RangeResult> ranges) {
  FixResult out;
  out.stamp_ns = epoch_stamp_ns;
  // One range per gNB: the newest usable one.
  std::map<uint32_t, const RangeResult*> best;
  for (const RangeResult& r : ranges) {
    if (r.reason != RejectReason::None || !std::isfinite(r.range_m)) continue;
    auto& b = best[r.gnb_id];
    if (!b || r.stamp_ns > b->stamp_ns) b = &r;
  }
  std::vector<RangeMeasurement> meas;
  std::vector<Eigen::Vector3d> p_g;
  std::vector<double> crlb;
  for (const auto& [id, r] : best) {
    const auto cell = cells_.find(id);
    if (cell == cells_.end()) continue;
    meas.push_back({id, cell->second.p_GinW, r->range_m, r->sigma_m, r->nlos_score});
    p_g.push_back(cell->second.p_GinW);
    crlb.push_back(std::max(std::isfinite(r->range_crlb_m) ? r->range_crlb_m : r->sigma_m, 1e-6));
  }
  out.ranges = std::move(ranges);
  if (static_cast<int>(meas.size()) < cfg_.min_gnbs) {
    out.reason = RejectReason::TooFewGnbs;
    ++rejects_[static_cast<std::size_t>(out.reason)];
    return out;
  }
  const Eigen::Vector3d p0 = centre();
  const double z_prior = cfg_.z_prior_mode == ZPriorMode::LastFix && last_fix_ ? last_fix_->z() : cfg_.z_prior_m;
  if (cfg_.solver == Solver::LeastSquares) {
    out.fix = nav::solve_nlos_weighted(meas, cfg_.nlos_weighting, cfg_.ls, p0, z_prior);
  } else {
    out.fix = solve_genetic(meas, cfg_.ga, Eigen::Vector3d(p0.x(), p0.y(), z_prior), rng_);
  }
  if (!out.fix.ok) {
    out.reason = RejectReason::SolverFailed;
    ++rejects_[static_cast<std::size_t>(out.reason)];
    return out;
  }
  const bool tdoa = cfg_.solver == Solver::LeastSquares && cfg_.ls.model == RangeModel::Tdoa;
  out.bound = radio::position_bound(p_g, crlb, out.fix.p_UinW, tdoa,
                                    cfg_.solver == Solver::LeastSquares ? cfg_.ls.z_prior_sigma_m : 0.0);
  last_fix_ = out.fix.p_UinW;
  last_clock_bias_m_ = out.fix.clock_bias_m;
  return out;
}

FixResult UeReceiver::process_epoch(const std::vector<radio::PrsObservation>& obs, int64_t now_ns,
                                    int64_t epoch_stamp_ns) {
  std::vector<RangeResult> ranges;
  ranges.reserve(obs.size());
  for (const radio::PrsObservation& o : obs) ranges.push_back(measure(o, now_ns));
  return solve(epoch_stamp_ns, std::move(ranges));
}

}  // namespace nr5g::ue_receiver
