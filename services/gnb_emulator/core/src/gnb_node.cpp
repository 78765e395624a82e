#include "nr5g/gnb_emulator/gnb_node.hpp"

namespace nr5g::gnb_emulator {

GnbNode::GnbNode(const radio::RadioConfig& radio, const std::vector<radio::CellConfig>& cells,
                 const ChannelConfig& channel, const Eigen::Vector3d& p_AinB, Sink sink)
    : cells_(cells),
      emulator_(radio, cells, channel),
      scheduler_(emulator_.epoch_period_ns(), p_AinB),
      sink_(std::move(sink)) {}

void GnbNode::ground_truth(const BasePose& pose) {
  for (const auto& e : scheduler_.feed(pose)) {
    NetworkEpoch out;
    out.pose = e;
    out.observations = emulator_.epoch(e.epoch_index, e.stamp_ns, e.p_AinW);
    out.bound = epoch_bound(e, out.observations, cells_);
    ++epochs_;
    if (sink_.epoch) sink_.epoch(out);
  }
}

}  // namespace nr5g::gnb_emulator
