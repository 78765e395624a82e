#include "nr5g/gnb_emulator/epoch_scheduler.hpp"

#include <stdexcept>

#include "nr5g/radio/bounds.hpp"

namespace nr5g::gnb_emulator {

EpochScheduler::EpochScheduler(int64_t period_ns, const Eigen::Vector3d& p_AinB)
    : period_ns_(period_ns), p_AinB_(p_AinB) {
  if (period_ns <= 0) throw std::invalid_argument("epoch period must be > 0");
}

std::vector<EpochPose> EpochScheduler::feed(const BasePose& pose) {
  std::vector<EpochPose> out;
  // Explicit return type: an Eigen expression returned by `auto` would dangle.
  auto antenna = [&](const Eigen::Vector3d& p, const Eigen::Quaterniond& q) -> Eigen::Vector3d {
    return p + q * p_AinB_;
  };
  if (!last_) {
    // Start on the first grid point at or after the first sample.
    next_index_ = (pose.stamp_ns + period_ns_ - 1) / period_ns_;
    if (next_index_ * period_ns_ == pose.stamp_ns) {
      out.push_back({next_index_, pose.stamp_ns, antenna(pose.p_BinW, pose.q_BtoW), pose.p_BinW});
      ++next_index_;
    }
    last_ = pose;
    return out;
  }
  if (pose.stamp_ns <= last_->stamp_ns) return out;
  const BasePose a = *last_;
  while (next_index_ * period_ns_ <= pose.stamp_ns) {
    const int64_t t = next_index_ * period_ns_;
    const double u = static_cast<double>(t - a.stamp_ns) / static_cast<double>(pose.stamp_ns - a.stamp_ns);
    const Eigen::Vector3d p = a.p_BinW + u * (pose.p_BinW - a.p_BinW);
    const Eigen::Quaterniond q = a.q_BtoW.slerp(u, pose.q_BtoW);
    out.push_back({next_index_, t, antenna(p, q), p});
    ++next_index_;
  }
  last_ = pose;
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
