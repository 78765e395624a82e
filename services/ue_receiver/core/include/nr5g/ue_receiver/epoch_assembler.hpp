// Groups the per-gNB PRS observations of the nr5g/prs stream into epochs.
// DDS delivers one writer's samples in order per instance (per gNB), but not
// necessarily across instances: a later epoch's observation of one gNB can
// overtake this epoch's observation of another (seen in runs: an epoch
// closed with one gNB heard). So up to `reorder_epochs` epochs are assembled
// at once. An epoch is handed out when every known gNB has reported, or when
// an observation `reorder_epochs` epochs newer arrives (a gNB in outage never
// reports); epochs always come out in epoch order, older partial ones first.
// Observations of an epoch already handed out are returned as `late`, for
// measure() to judge (stale / duplicate) without a spurious fix attempt.
// Shared by the ue_receiver service and the batch runner.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

#include "nr5g/radio/observation.hpp"

namespace nr5g::ue_receiver {

class EpochAssembler {
 public:
  struct Output {
    std::vector<std::vector<radio::PrsObservation>> epochs;  // in epoch order
    std::vector<radio::PrsObservation> late;
  };

  /// `expected`: observations per epoch (the number of known gNBs).
  explicit EpochAssembler(std::size_t expected, int64_t reorder_epochs = 4)
      : expected_(expected), reorder_epochs_(reorder_epochs) {}
  void set_expected(std::size_t expected) { expected_ = expected; }

  Output add(radio::PrsObservation obs);
  /// The source says every observation of epochs <= `epoch_index` has been
  /// sent (gnb_emulator's progress): hands them out now, partial or not,
  /// instead of waiting for newer epochs; later observations of them are late.
  Output close_through(int64_t epoch_index);
  /// Hands out every epoch being assembled (end of stream).
  Output flush();
  /// Some epoch is waiting for observations.
  bool pending() const { return !pending_.empty(); }

 private:
  /// Moves pending epochs with index <= `upto` to `out`, in order.
  void emit_upto(int64_t upto, Output& out);

  std::size_t expected_;
  int64_t reorder_epochs_;
  int64_t last_emitted_ = -1;
  std::map<int64_t, std::vector<radio::PrsObservation>> pending_;
};

}  // namespace nr5g::ue_receiver
