#include "nr5g/factor_graph/factor_graph_node.hpp"

namespace nr5g::factor_graph {

FactorGraphNode::FactorGraphNode(const SmootherConfig& cfg, time::Ns epoch_ns, bool tdoa, Sink sink)
    : smoother_(cfg),
      epoch_ns_(epoch_ns),
      tdoa_(tdoa),
      loose_(cfg.coupling == Coupling::Loose),
      sink_(std::move(sink)) {}

bool FactorGraphNode::imu(const nav::ImuSample& s) {
  const uint64_t before = smoother_.counters().accepted_of(nav::Stream::Imu);
  smoother_.add_imu(s);
  if (smoother_.counters().accepted_of(nav::Stream::Imu) == before) return false;  // refused: counted there
  const auto l = smoother_.latest();
  if (!l.valid) return true;
  if (l.coasting != coasting_) {
    coasting_ = l.coasting;
    if (sink_.coasting) sink_.coasting(coasting_, l.stamp_ns);
  }
  ++published_;
  if (sink_.localization) sink_.localization(l);
  return true;
}

bool FactorGraphNode::measurements(const radio::MeasurementEpoch& m) {
  if (loose_) return true;
  nav::RangeEpoch e;
  e.stamp_ns = m.stamp_ns;
  e.tdoa = tdoa_;
  for (const auto& g : m.gnbs) {
    if (!(g.flags & radio::kMeasRangeValid)) continue;
    const auto it = p_GinW_.find(g.gnb_id);
    if (it == p_GinW_.end()) continue;
    e.ranges.push_back({g.gnb_id, it->second, g.range_m, g.range_sigma_m, g.nlos_score});
  }
  if (e.ranges.empty()) return false;  // nothing usable (unknown gNBs or no valid range)
  smoother_.add_range_epoch(e);
  return true;
}

void FactorGraphNode::ue_pose(const nav::PositionFix& f) {
  if (!loose_ || f.stamp_ns < next_fix_ns_) return;
  next_fix_ns_ = (f.stamp_ns / epoch_ns_ + 1) * epoch_ns_;
  smoother_.add_position_fix(f);
}

}  // namespace nr5g::factor_graph
