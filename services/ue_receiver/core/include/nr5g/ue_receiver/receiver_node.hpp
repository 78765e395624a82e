// The ue_receiver node: the UEB's policies around UeReceiver, for the DDS
// shell and the batch runner alike. It learns the cells as they are
// announced (nr5g/cell_info), assembles each epoch's per-gNB PRS
// observations, keeps the receiver's clock (network time as the PRS stream
// tells it), measures, multilaterates and hands out one ReceiverEpoch per
// epoch: the measurements (nr5g/ue_measurements) and, when the epoch gave
// one, the fix (nr5g/ue_fix). Rejects go to the sink with what was rejected.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "nr5g/radio/measurements.hpp"
#include "nr5g/ue_receiver/epoch_assembler.hpp"
#include "nr5g/ue_receiver/fix_quality.hpp"
#include "nr5g/ue_receiver/pru_corrections.hpp"
#include "nr5g/ue_receiver/ue_receiver.hpp"

namespace nr5g::ue_receiver {

struct ReceiverEpoch {
  int64_t epoch_index = 0;
  int64_t stamp_ns = 0;                  ///< epoch_index · the epoch period
  radio::MeasurementEpoch measurements;  ///< every gNB heard but unknown or non-finite ones
  FixResult result;                      ///< result.reason None: result.fix is the fix
  FixQuality quality;                    ///< valid when the fix is
  std::vector<uint32_t> heard;           ///< the gNBs of the epoch's observations
  bool has_fix() const { return result.reason == RejectReason::None; }
};

/// What a reject was about: one gNB's PRS (in an epoch or late), or the fix.
enum class RejectKind { Prs, Fix };

class ReceiverNode {
 public:
  struct Sink {
    std::function<void(const ReceiverEpoch&)> epoch;
    /// `what` names it ("PRS of gNB 3", "fix of epoch 12 (heard gNBs 1,2)").
    std::function<void(RejectKind, RejectReason, const std::string& what)> reject;
    /// A PRU correction refused (on arrival or when applied); `what` names it.
    std::function<void(PruRefusal, const std::string& what)> pru_refused;
  };

  ReceiverNode(const radio::RadioConfig& radio, const UeReceiverConfig& cfg, int64_t epoch_period_ns, bool tdoa,
               Sink sink);

  /// A cell announcement: the cell and how many the network announces in all.
  /// Learns a cell; false (not learnt) when its PRS n_ID is outside
  /// 0..4095 (every epoch with it would throw building the reference).
  bool cell(const radio::CellConfig& c, uint32_t announced);
  /// The cells learnt so far; complete(): no epoch is lost to "unknown gNB".
  const radio::CellTable& cells() const { return cells_; }

  /// One gNB's observation of an epoch; complete epochs are handed out.
  void prs(const radio::PrsObservation& obs);
  /// The source has sent every observation of epochs <= `epoch_index`.
  void close_through(int64_t epoch_index);
  /// End of input: every epoch being assembled is handed out.
  void flush();
  /// A PRU's corrections (nr5g/pru_corrections): applied to the ranges of
  /// the epochs handled from now on when ue_receiver.pru_corrections is
  /// enabled (ignored otherwise).
  void pru_corrections(const radio::PruCorrections& set);
  const PruCorrectionTable& pru_table() const { return pru_; }

  int64_t epoch_period_ns() const { return period_ns_; }
  uint64_t epochs() const { return epochs_; }
  uint64_t fixes() const { return fixes_; }
  const UeReceiver& receiver() const { return receiver_; }

 private:
  void handle(const EpochAssembler::Output& out);
  void process(const std::vector<radio::PrsObservation>& obs);

  UeReceiverConfig cfg_;
  int64_t period_ns_;
  bool tdoa_;
  Sink sink_;
  UeReceiver receiver_;
  PruCorrectionTable pru_;
  EpochAssembler assembler_{0};
  radio::CellTable cells_;
  int64_t clock_ns_ = -1;  ///< latest accepted epoch: the receiver's notion of now
  uint64_t epochs_ = 0, fixes_ = 0;
};

}  // namespace nr5g::ue_receiver
