// Groups the per-gNB PRS observations of the nr5g/prs stream into epochs.
// An epoch is complete when every known gNB has reported, or when the first
// observation of a later epoch arrives (a gNB in outage never reports).
// Observations of an epoch already handed out are returned as `late`, for
// measure() to judge (stale / duplicate) without a spurious fix attempt.
// Shared by the ue_receiver service and the batch runner.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "nr5g/radio/observation.hpp"

namespace nr5g::ue_receiver {

class EpochAssembler {
 public:
  struct Output {
    std::vector<std::vector<radio::PrsObservation>> epochs;  // complete, in epoch order
    std::vector<radio::PrsObservation> late;
  };

  /// `expected`: observations per epoch (the number of known gNBs).
  explicit EpochAssembler(std::size_t expected) : expected_(expected) {}
  void set_expected(std::size_t expected) { expected_ = expected; }

  Output add(radio::PrsObservation obs);
  /// Hands out the epoch being assembled, if any (end of stream).
  Output flush();

 private:
  std::size_t expected_;
  bool open_ = false;
  int64_t current_ = -1;
  std::vector<radio::PrsObservation> pending_;
};

}  // namespace nr5g::ue_receiver
