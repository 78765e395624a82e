#include "nr5g/ue_receiver/receiver_node.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <set>

namespace nr5g::ue_receiver {

ReceiverNode::ReceiverNode(const radio::RadioConfig& radio, const UeReceiverConfig& cfg, int64_t epoch_period_ns,
                           bool tdoa, Sink sink)
    : cfg_(cfg),
      period_ns_(epoch_period_ns),
      tdoa_(tdoa),
      sink_(std::move(sink)),
      receiver_(radio, {}, cfg),
      pru_(cfg.pru) {}

void ReceiverNode::pru_corrections(const radio::PruCorrections& set) {
  if (!cfg_.pru.enabled) return;
  std::set<uint32_t> known;
  for (const auto& c : cells_.list()) known.insert(c.gnb_id);
  for (const auto& r : pru_.update(set, clock_ns_, [&](uint32_t id) { return known.count(id) > 0; }))
    if (sink_.pru_refused)
      sink_.pru_refused(r.why, "PRU " + std::to_string(set.pru_id) + " correction of gNB " + std::to_string(r.gnb_id));
}

bool ReceiverNode::cell(const radio::CellConfig& c, uint32_t announced) {
  // A fuzz finding (docs/results/2026-12-18-fuzzing.md): a cell_info with
  // prs_id > 4095 was learnt, and then every epoch holding that gNB threw
  // in prs_c_init (std::invalid_argument), losing the whole epoch.
  if (c.n_id > 4095) return false;  // n_ID^PRS is 0..4095 (TS 38.211 7.4.1.7.2)
  cells_.learn(c, announced);
  receiver_.set_cells(cells_.list());
  assembler_.set_expected(cells_.known());
  return true;
}

void ReceiverNode::prs(const radio::PrsObservation& obs) {
  // An epoch is stamped index x period (process()), so the index must be
  // the epoch the observation's (guarded) stamp lies in, give or take one:
  // else one sample with a plausible stamp and an absurd index would
  // publish an epoch far in the future (or overflow the product). Found by
  // the fuzz harness ue_receiver (docs/results/2026-12-18-fuzzing.md).
  if (obs.epoch_index < 0 || obs.stamp_ns < 0 || obs.stamp_ns > INT64_MAX - 2 * period_ns_ ||
      std::abs(obs.stamp_ns / period_ns_ - obs.epoch_index) > 1) {
    if (sink_.reject)
      sink_.reject(RejectKind::Prs, RejectReason::EpochMismatch,
                   "PRS of gNB " + std::to_string(obs.gnb_id) + " (epoch " + std::to_string(obs.epoch_index) +
                       " stamped " + std::to_string(obs.stamp_ns) + " ns)");
    return;
  }
  auto out = assembler_.add(obs);
  for (const auto& o : out.late) {
    const int64_t now = clock_ns_ < 0 ? o.stamp_ns : clock_ns_ + period_ns_;
    const auto r = receiver_.measure(o, now);
    if (r.reason != RejectReason::None && sink_.reject)
      sink_.reject(RejectKind::Prs, r.reason, "late PRS of gNB " + std::to_string(o.gnb_id));
  }
  out.late.clear();
  handle(out);
}

void ReceiverNode::close_through(int64_t epoch_index) { handle(assembler_.close_through(epoch_index)); }

void ReceiverNode::flush() { handle(assembler_.flush()); }

void ReceiverNode::handle(const EpochAssembler::Output& out) {
  for (const auto& e : out.epochs) process(e);
}

void ReceiverNode::process(const std::vector<radio::PrsObservation>& obs) {
  // An epoch heard only from unknown gNBs is no epoch: their stamps passed
  // no guard (the shell has a stamp stream per known gNB only), and its
  // output would carry such a stamp into nr5g/ue_measurements and the
  // lockstep progress. A fuzz finding (docs/results/2026-12-18-fuzzing.md).
  const auto& known = cells_.list();
  if (std::none_of(obs.begin(), obs.end(), [&](const radio::PrsObservation& o) {
        return std::any_of(known.begin(), known.end(),
                           [&](const radio::CellConfig& c) { return c.gnb_id == o.gnb_id; });
      })) {
    // Each still goes through the receiver, which refuses it as unknown_gnb
    // at its first check and counts it with its other rejects (the exit
    // summary, UeReceiver::rejects).
    for (const auto& o : obs) {
      const RangeResult r = receiver_.measure(o, o.stamp_ns);
      if (sink_.reject) sink_.reject(RejectKind::Prs, r.reason, "PRS of gNB " + std::to_string(o.gnb_id));
    }
    return;
  }
  ReceiverEpoch out;
  out.epoch_index = obs.front().epoch_index;
  out.stamp_ns = out.epoch_index * period_ns_;
  // The receiver's clock is network time as the PRS stream tells it: an
  // epoch heard from at least min_gnbs gNBs is consistent evidence of the
  // time (it also resynchronises after an outage); a partial epoch must fit
  // the clock, or its samples are stale / future.
  std::set<uint32_t> heard;
  for (const auto& o : obs) heard.insert(o.gnb_id);
  out.heard.assign(heard.begin(), heard.end());
  int64_t now = clock_ns_ < 0 ? out.stamp_ns : clock_ns_ + period_ns_;
  if (static_cast<int>(heard.size()) >= cfg_.min_gnbs) now = std::max(now, out.stamp_ns);
  std::vector<RangeResult> ranges;
  ranges.reserve(obs.size());
  for (const radio::PrsObservation& o : obs) ranges.push_back(receiver_.measure(o, now));
  if (cfg_.pru.enabled && !pru_.empty()) {  // the PRU's corrections, before the fix (pru_corrections.hpp)
    const Eigen::Vector3d p_ue = receiver_.last_fix().value_or(cfg_.initial_position_m);
    for (RangeResult& r : ranges)
      if (const PruRefusal why = pru_.apply(r, now, p_ue); why != PruRefusal::None && sink_.pru_refused)
        sink_.pru_refused(
            why, "PRU correction of gNB " + std::to_string(r.gnb_id) + " at epoch " + std::to_string(out.epoch_index));
  }
  out.result = receiver_.solve(out.stamp_ns, std::move(ranges));
  for (const auto& r : out.result.ranges)
    if (r.reason == RejectReason::None) clock_ns_ = std::max(clock_ns_, out.stamp_ns);
  ++epochs_;

  out.measurements.stamp_ns = out.stamp_ns;
  out.measurements.epoch = static_cast<uint64_t>(out.epoch_index);
  for (const auto& r : out.result.ranges) {
    if (r.reason != RejectReason::None) {
      if (sink_.reject) sink_.reject(RejectKind::Prs, r.reason, "PRS of gNB " + std::to_string(r.gnb_id));
      if (r.reason == RejectReason::UnknownGnb || r.reason == RejectReason::NonFinite) continue;
    }
    radio::GnbMeasurement g;
    g.gnb_id = r.gnb_id;
    g.range_m = r.range_m;
    g.range_sigma_m = r.sigma_m;
    g.rssi_dbm = r.rssi_dbm;
    g.snr_db = r.snr_out_db;
    g.range_crlb_m = r.range_crlb_m;
    if (r.reason == RejectReason::None) g.flags |= radio::kMeasValid | radio::kMeasRangeValid;
    if (std::isfinite(r.rssi_dbm)) g.flags |= radio::kMeasRssiValid;
    if (r.reason == RejectReason::LowSnr) g.flags |= radio::kMeasLowSnr;
    g.reject_reason = static_cast<uint8_t>(r.reason);
    if (r.reason == RejectReason::None) {  // the evidence of a usable range only
      g.first_path_rel_db = r.evidence.first_path_rel_db;
      g.strongest_delay_s = r.evidence.strongest_delay_s;
      g.rms_delay_spread_s = r.evidence.rms_delay_spread_s;
      g.cir_kurtosis = r.evidence.kurtosis;
      g.nlos_score = r.nlos_score;
      if (r.nlos_flag) g.flags |= radio::kMeasNlos;
      if (r.pru_corrected) {
        g.flags |= radio::kMeasPruCorrected;
        g.pru_correction_m = r.pru_correction_m;
      }
    }
    out.measurements.gnbs.push_back(g);
  }
  if (out.has_fix()) {
    out.quality = fix_quality(out.result, cells_.list(), tdoa_);
    ++fixes_;
  } else if (sink_.reject) {
    std::string ids;
    for (const auto id : out.heard) ids += (ids.empty() ? "" : ",") + std::to_string(id);
    sink_.reject(RejectKind::Fix, out.result.reason,
                 "fix of epoch " + std::to_string(out.epoch_index) + " (heard gNBs " + ids + ")");
  }
  if (sink_.epoch) sink_.epoch(out);
}

}  // namespace nr5g::ue_receiver
