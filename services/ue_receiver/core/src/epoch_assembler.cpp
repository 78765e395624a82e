#include "nr5g/ue_receiver/epoch_assembler.hpp"

namespace nr5g::ue_receiver {

EpochAssembler::Output EpochAssembler::add(radio::PrsObservation obs) {
  Output out;
  if (obs.epoch_index < current_ || (obs.epoch_index == current_ && !open_)) {
    out.late.push_back(std::move(obs));
    return out;
  }
  if (obs.epoch_index > current_) {
    if (open_ && !pending_.empty()) out.epochs.push_back(std::move(pending_));
    pending_.clear();
    current_ = obs.epoch_index;
    open_ = true;
  }
  pending_.push_back(std::move(obs));
  if (expected_ > 0 && pending_.size() >= expected_) {
    out.epochs.push_back(std::move(pending_));
    pending_.clear();
    open_ = false;
  }
  return out;
}

EpochAssembler::Output EpochAssembler::flush() {
  Output out;
  if (open_ && !pending_.empty()) out.epochs.push_back(std::move(pending_));
  pending_.clear();
  open_ = false;
  return out;
}

}  // namespace nr5g::ue_receiver
