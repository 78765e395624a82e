#include "nr5g/pru/pru_node.hpp"

#include <climits>
#include <cstdlib>

namespace nr5g::pru {

PruNode::PruNode(const radio::RadioConfig& radio, const ue_receiver::UeReceiverConfig& rx, const PruConfig& cfg,
                 int64_t epoch_period_ns, Sink sink)
    : period_ns_(epoch_period_ns), sink_(std::move(sink)), corrector_(radio, rx, cfg) {}

bool PruNode::cell(const radio::CellConfig& c, uint32_t announced) {
  if (c.n_id > 4095) return false;  // as ReceiverNode::cell (a fuzz finding)
  cells_.learn(c, announced);
  corrector_.set_cells(cells_.list());
  assembler_.set_expected(cells_.known());
  return true;
}

void PruNode::prs(const radio::PrsObservation& obs) {
  // As ReceiverNode::prs (a fuzz finding): an epoch is stamped index x
  // period, so the index must be the epoch the stamp lies in (+-1).
  if (obs.epoch_index < 0 || obs.stamp_ns < 0 || obs.stamp_ns > INT64_MAX - 2 * period_ns_ ||
      std::abs(obs.stamp_ns / period_ns_ - obs.epoch_index) > 1) {
    if (sink_.reject)
      sink_.reject(PruReject::Receiver, "PRS of gNB " + std::to_string(obs.gnb_id) + " (epoch_mismatch: epoch " +
                                            std::to_string(obs.epoch_index) + " stamped " +
                                            std::to_string(obs.stamp_ns) + " ns)");
    return;
  }
  auto out = assembler_.add(obs);
  for (const auto& o : out.late)
    if (sink_.reject) sink_.reject(PruReject::Receiver, "late PRS of gNB " + std::to_string(o.gnb_id));
  out.late.clear();
  handle(out);
}

void PruNode::close_through(int64_t epoch_index) { handle(assembler_.close_through(epoch_index)); }

void PruNode::flush() { handle(assembler_.flush()); }

void PruNode::handle(const ue_receiver::EpochAssembler::Output& out) {
  for (const auto& e : out.epochs) epoch(e);
}

void PruNode::epoch(const std::vector<radio::PrsObservation>& obs) {
  if (obs.empty()) return;
  const PruEpochResult r = corrector_.epoch(obs.front().epoch_index * period_ns_, obs);
  ++epochs_;
  if (r.updated) ++updates_;
  if (sink_.reject)
    for (const PruRangeUse& u : r.ranges)
      if (u.reason != PruReject::None) {
        std::string what = "PRU range of gNB " + std::to_string(u.gnb_id);
        if (u.reason == PruReject::Receiver) what += std::string(" (") + ue_receiver::to_string(u.receiver) + ")";
        sink_.reject(u.reason, what);
      }
  if (sink_.epoch) sink_.epoch(r);
}

}  // namespace nr5g::pru
