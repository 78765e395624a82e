#include "nr5g/gnb_emulator/gnb_node.hpp"

namespace nr5g::gnb_emulator {
namespace {

/// Each cell's PRS slot after the epoch stamp, when the scenario emulates
/// each gNB at its own slot (otherwise none: one position per epoch).
std::vector<int64_t> slot_lags(const radio::RadioConfig& radio, const std::vector<radio::CellConfig>& cells,
                               const ChannelConfig& channel) {
  std::vector<int64_t> lags;
  if (channel.timing.slot_geometry != SlotGeometry::Slot) return lags;
  for (const auto& c : cells) lags.push_back(radio::prs_slot_stamp_ns(radio, c, 0));
  return lags;
}

}  // namespace

GnbNode::GnbNode(const radio::RadioConfig& radio, const std::vector<radio::CellConfig>& cells,
                 const ChannelConfig& channel, const Eigen::Vector3d& p_AinB, Sink sink)
    : cells_(cells),
      announced_(surveyed_cells(cells, channel.timing, channel.seed ^ 0x5e7e1ull)),
      emulator_(radio, cells, channel),
      scheduler_(emulator_.epoch_period_ns(), p_AinB, slot_lags(radio, cells, channel)),
      sink_(std::move(sink)) {}

void GnbNode::ground_truth(const BasePose& pose) {
  for (const auto& e : scheduler_.feed(pose)) {
    NetworkEpoch out;
    out.pose = e;
    out.observations =
        emulator_.epoch(e.epoch_index, e.stamp_ns, e.p_AinW, e.p_AinW_slot.empty() ? nullptr : &e.p_AinW_slot);
    out.bound = epoch_bound(e, out.observations, cells_);
    ++epochs_;
    if (sink_.epoch) sink_.epoch(out);
  }
}

}  // namespace nr5g::gnb_emulator
