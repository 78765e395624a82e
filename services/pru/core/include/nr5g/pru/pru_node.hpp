// The pru node: the PRU's policies around PruCorrector, for the DDS shell
// and the batch runner alike. It learns the cells as they are announced
// (nr5g/cell_info), assembles each of its PRS epochs (nr5g/prs under its
// own id) and hands out the corrections after each (nr5g/pru_corrections).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "nr5g/pru/pru_corrector.hpp"
#include "nr5g/ue_receiver/epoch_assembler.hpp"

namespace nr5g::pru {

class PruNode {
 public:
  struct Sink {
    /// After every PRU epoch that had a known gNB: the corrections and how each range was used.
    std::function<void(const PruEpochResult&)> epoch;
    /// A range that did not update its correction; `what` names it.
    std::function<void(PruReject, const std::string& what)> reject;
  };

  PruNode(const radio::RadioConfig& radio, const ue_receiver::UeReceiverConfig& rx, const PruConfig& cfg,
          int64_t epoch_period_ns, Sink sink);

  /// Learns a cell; false (not learnt) when its PRS n_ID is outside 0..4095.
  bool cell(const radio::CellConfig& c, uint32_t announced);
  const radio::CellTable& cells() const { return cells_; }
  /// One of the PRU's observations (robot_id: the PRU's id); complete epochs are handled.
  void prs(const radio::PrsObservation& obs);
  /// Every observation of epochs <= epoch_index has been sent.
  void close_through(int64_t epoch_index);
  void flush();
  /// A whole epoch at once (the batch runner).
  void epoch(const std::vector<radio::PrsObservation>& obs);

  uint64_t epochs() const { return epochs_; }
  uint64_t updates() const { return updates_; }
  const PruCorrector& corrector() const { return corrector_; }

 private:
  void handle(const ue_receiver::EpochAssembler::Output& out);

  int64_t period_ns_;
  Sink sink_;
  PruCorrector corrector_;
  ue_receiver::EpochAssembler assembler_{0, 1};
  radio::CellTable cells_;
  uint64_t epochs_ = 0, updates_ = 0;
};

}  // namespace nr5g::pru
