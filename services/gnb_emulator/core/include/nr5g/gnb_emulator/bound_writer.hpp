// bound.csv: the per-epoch ranging and position bounds of a run
// (results/<run>/<scenario>/bound.csv, docs/radio.md). Written by the
// gnb_emulator service and the batch runner; read by nr5g_report.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "nr5g/gnb_emulator/epoch_scheduler.hpp"

namespace nr5g::gnb_emulator {

/// bound.csv: one row per epoch, the CRLB of every configured gNB (NaN when
/// it did not transmit, e.g. in an outage) and the PEB/HEB at the true position.
class BoundWriter {
 public:
  /// Creates parent directories; throws std::runtime_error naming the path.
  BoundWriter(const std::string& path, const std::vector<radio::CellConfig>& cells);
  ~BoundWriter();
  BoundWriter(const BoundWriter&) = delete;
  BoundWriter& operator=(const BoundWriter&) = delete;
  void write(const EpochBound& b);
  /// Closes and renames into place; idempotent.
  void close();

 private:
  std::string path_;
  std::vector<radio::CellConfig> cells_;
  std::FILE* f_ = nullptr;
};

}  // namespace nr5g::gnb_emulator
