#include "nr5g/gnb_emulator/epoch_scheduler.hpp"

#include <algorithm>
#include <stdexcept>

#include "nr5g/radio/bounds.hpp"

namespace nr5g::gnb_emulator {

EpochScheduler::EpochScheduler(int64_t period_ns, const Eigen::Vector3d& p_AinB, std::vector<int64_t> slot_lags_ns)
    : period_ns_(period_ns), p_AinB_(p_AinB), lags_ns_(std::move(slot_lags_ns)) {
  if (period_ns <= 0) throw std::invalid_argument("epoch period must be > 0");
  for (int64_t l : lags_ns_) {
    if (l < 0 || l >= period_ns) throw std::invalid_argument("slot lags must lie in [0, epoch period)");
    max_lag_ns_ = std::max(max_lag_ns_, l);
  }
}

namespace {

/// The pose at `t` from the two samples around it (a.stamp ≤ t ≤ b.stamp).
BasePose interpolate(const BasePose& a, const BasePose& b, int64_t t) {
  if (b.stamp_ns == a.stamp_ns) return b;
  const double u = static_cast<double>(t - a.stamp_ns) / static_cast<double>(b.stamp_ns - a.stamp_ns);
  return {t, a.p_BinW + u * (b.p_BinW - a.p_BinW), a.q_BtoW.slerp(u, b.q_BtoW)};
}

}  // namespace

std::vector<EpochPose> EpochScheduler::feed(const BasePose& pose) {
  // One mechanism with or without slot lags (max_lag_ns_ = 0: an epoch is out
  // as soon as the truth reaches its stamp).
  std::vector<EpochPose> out;
  if (!history_.empty() && pose.stamp_ns <= history_.back().stamp_ns) return out;
  if (history_.empty()) next_index_ = (pose.stamp_ns + period_ns_ - 1) / period_ns_;
  history_.push_back(pose);
  // The pose at t from the history (t within it).
  auto at = [&](int64_t t) -> BasePose {
    for (std::size_t j = 1; j < history_.size(); ++j)
      if (history_[j].stamp_ns >= t) return interpolate(history_[j - 1], history_[j], t);
    return history_.back();
  };
  while (next_index_ * period_ns_ + max_lag_ns_ <= pose.stamp_ns) {
    const int64_t t = next_index_ * period_ns_;
    const BasePose b = at(t);
    EpochPose e{next_index_, t, b.p_BinW + b.q_BtoW * p_AinB_, b.p_BinW, {}};
    for (int64_t lag : lags_ns_) {
      const BasePose s = at(t + lag);
      e.p_AinW_slot.push_back(s.p_BinW + s.q_BtoW * p_AinB_);
    }
    out.push_back(std::move(e));
    ++next_index_;
  }
  // Keep one sample at or before the next epoch's stamp.
  while (history_.size() >= 2 && history_[1].stamp_ns <= next_index_ * period_ns_) history_.pop_front();
  return out;
}

EpochBound epoch_bound(const EpochPose& epoch, const std::vector<radio::PrsObservation>& observations,
                       const std::vector<radio::CellConfig>& cells) {
  EpochBound b;
  b.epoch_index = epoch.epoch_index;
  b.stamp_ns = epoch.stamp_ns;
  std::vector<Eigen::Vector3d> p_GinW;
  for (const auto& obs : observations) {
    for (const auto& c : cells)
      if (c.gnb_id == obs.gnb_id) {
        p_GinW.push_back(c.p_GinW);
        b.gnb_ids.push_back(obs.gnb_id);
        b.range_crlb_m.push_back(obs.truth.range_crlb_m);
        b.snr_out_db.push_back(obs.truth.snr_out_db);
        b.nlos_random.push_back(obs.truth.nlos_excess_s > 0.0);
      }
  }
  if (p_GinW.size() >= 3) {
    const auto g = radio::position_bound(p_GinW, b.range_crlb_m, epoch.p_AinW, false);
    b.peb_m = g.peb_m;
    b.heb_m = g.heb_m;
    b.observable = g.observable;
  }
  return b;
}

}  // namespace nr5g::gnb_emulator
