#include "nr5g/ue_receiver/epoch_assembler.hpp"

namespace nr5g::ue_receiver {

void EpochAssembler::emit_upto(int64_t upto, Output& out) {
  while (!pending_.empty() && pending_.begin()->first <= upto) {
    last_emitted_ = pending_.begin()->first;
    out.epochs.push_back(std::move(pending_.begin()->second));
    pending_.erase(pending_.begin());
  }
}

EpochAssembler::Output EpochAssembler::add(radio::PrsObservation obs) {
  Output out;
  const int64_t k = obs.epoch_index;
  if (k <= last_emitted_) {
    out.late.push_back(std::move(obs));
    return out;
  }
  auto& epoch = pending_[k];
  epoch.push_back(std::move(obs));
  if (expected_ > 0 && epoch.size() >= expected_) {
    emit_upto(k, out);  // older partial epochs first, then this complete one
  } else {
    emit_upto(k - reorder_epochs_, out);  // give up waiting on epochs this far behind
  }
  return out;
}

EpochAssembler::Output EpochAssembler::close_through(int64_t epoch_index) {
  Output out;
  emit_upto(epoch_index, out);
  if (epoch_index > last_emitted_) last_emitted_ = epoch_index;
  return out;
}

EpochAssembler::Output EpochAssembler::flush() {
  Output out;
  if (!pending_.empty()) emit_upto(pending_.rbegin()->first, out);
  return out;
}

}  // namespace nr5g::ue_receiver
