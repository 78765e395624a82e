// The scenario's cells and radio settings (YAML sections `cells:` and `radio:`),
// shared by the emulator (what is transmitted) and the receiver (what to expect,
// learnt from nr5g/cell_info in the services).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nr5g/common/config.hpp"
#include "nr5g/radio/link_budget.hpp"
#include "nr5g/radio/numerology.hpp"
#include "nr5g/radio/prs.hpp"

namespace nr5g::radio {

struct RadioConfig {
  std::string band = "n78";
  Numerology numerology;
  bool nonstandard_scs = false;  // 240 kHz PRS (the paper's FR2), not a legal PRS numerology
  PrsResource prs;
  double epoch_hz = 25.0;  // PRS epoch (the paper's 5G rate: 25 Hz FR1, 35 Hz FR2)
  LinkBudget link;         // defaults for every cell; a cell may override power/gain
};

struct CellConfig {
  uint32_t gnb_id = 0;
  Eigen::Vector3d p_GinW{0.0, 0.0, 25.0};  // antenna phase centre in W (z = height, default 25 m)
  uint32_t n_id = 0;                       // PRS sequence ID (TS 38.211 §7.4.1.7.2), 0..4095
  uint32_t slot_offset = 0;                // PRS slot within the epoch (others muted in it)
  double tx_power_dbm = 46.0;
  double antenna_gain_dbi = 15.0;
};

/// The cells a receiver has learnt from the network's announcements
/// (nr5g/cell_info: each cell with how many the network announces in all).
class CellTable {
 public:
  /// Learns (or updates) one cell; `announced` is the network's total.
  void learn(const CellConfig& c, uint32_t announced);
  /// Every announced cell is known.
  bool complete() const { return announced_ > 0 && cells_.size() >= announced_; }
  std::size_t known() const { return cells_.size(); }
  uint32_t announced() const { return announced_; }
  /// The known cells, by gNB id.
  const std::vector<CellConfig>& list() const { return list_; }

 private:
  std::map<uint32_t, CellConfig> cells_;
  std::vector<CellConfig> list_;
  uint32_t announced_ = 0;
};

/// Reads `radio:` from the scenario root; validates numerology, band and PRS
/// resource; calls check_unknown() on the section.
RadioConfig parse_radio(const config::Node& root);
/// Reads `cells:` (a list); ids and n_IDs unique, slot offsets distinct (the
/// paper's muting); calls check_unknown() on each entry.
std::vector<CellConfig> parse_cells(const config::Node& root, const RadioConfig& radio);

/// Carrier range of the bands we know (Hz); throws for an unknown band.
void band_limits_hz(const std::string& band, double& lo, double& hi);

/// Slot number within the frame (n_s,f) in which `cell` sends its PRS in the
/// epoch starting at `epoch_stamp_ns`.
uint32_t prs_slot(const RadioConfig& radio, const CellConfig& cell, int64_t epoch_stamp_ns);
/// Time of that slot's start (ns).
int64_t prs_slot_stamp_ns(const RadioConfig& radio, const CellConfig& cell, int64_t epoch_stamp_ns);

}  // namespace nr5g::radio
