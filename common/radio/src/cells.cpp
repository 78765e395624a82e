#include "nr5g/radio/cells.hpp"

#include <set>
#include <stdexcept>

namespace nr5g::radio {

void CellTable::learn(const CellConfig& c, uint32_t announced) {
  cells_[c.gnb_id] = c;
  announced_ = announced;
  list_.clear();
  for (const auto& [id, known] : cells_) list_.push_back(known);
}

void band_limits_hz(const std::string& band, double& lo, double& hi) {
  struct Band {
    const char* name;
    double lo_ghz, hi_ghz;
  };
  // TS 38.101-1/-2 operating bands (downlink) that the scenarios use.
  static constexpr Band kBands[] = {{"n77", 3.3, 4.2},    {"n78", 3.3, 3.8},     {"n79", 4.4, 5.0},
                                    {"n257", 26.5, 29.5}, {"n258", 24.25, 27.5}, {"n260", 37.0, 40.0},
                                    {"n261", 27.5, 28.35}};
  for (const Band& b : kBands)
    if (band == b.name) {
      lo = b.lo_ghz * 1e9;
      hi = b.hi_ghz * 1e9;
      return;
    }
  throw std::invalid_argument("unknown band '" + band + "' (n77, n78, n79, n257, n258, n260, n261)");
}

RadioConfig parse_radio(const config::Node& root) {
  const config::Node r = root.child("radio");
  RadioConfig out;
  out.band = r.choice("band", {"n77", "n78", "n79", "n257", "n258", "n260", "n261"});
  const double carrier_hz = r.number("carrier_hz", 4e8, 1e11, "Hz");
  double lo = 0, hi = 0;
  band_limits_hz(out.band, lo, hi);
  if (carrier_hz < lo || carrier_hz > hi)
    throw config::ConfigError(r.where("carrier_hz") + ": outside band " + out.band);
  const int scs = static_cast<int>(r.integer("scs_khz", 15, 240));
  const int n_fft = static_cast<int>(r.integer("fft_size", 128, 8192));
  out.nonstandard_scs = r.flag("allow_nonstandard_scs", out.nonstandard_scs);
  const config::Node p = r.child("prs");
  out.prs.n_prb = static_cast<int>(p.integer("n_prb", 24, 272));
  out.prs.comb = static_cast<int>(p.integer("comb", 2, 12, out.prs.comb));
  out.prs.n_symbols = static_cast<int>(p.integer("n_symbols", 1, 12, out.prs.n_symbols));
  out.prs.l_start = static_cast<int>(p.integer("l_start", 0, 13, out.prs.l_start));
  out.prs.k_offset = static_cast<int>(p.integer("k_offset", 0, 11, out.prs.k_offset));
  try {
    out.numerology = make_numerology(scs, n_fft, out.prs.n_prb, carrier_hz, out.nonstandard_scs);
    validate(out.prs);
  } catch (const std::invalid_argument& e) {
    throw config::ConfigError(r.where("prs") + ": " + e.what());
  }
  out.epoch_hz = r.number("epoch_hz", 0.1, 1000.0, "Hz");
  const config::Node l = r.child("link");
  out.link.tx_power_dbm = l.number("tx_power_dbm", -30.0, 80.0, "dBm");
  out.link.tx_antenna_gain_dbi = l.number("gnb_antenna_gain_dbi", -10.0, 40.0, "dBi");
  out.link.rx_antenna_gain_dbi = l.number("ue_antenna_gain_dbi", -10.0, 30.0, "dBi");
  out.link.noise_figure_db = l.number("noise_figure_db", 0.0, 20.0, "dB");
  out.link.other_losses_db = l.number("other_losses_db", 0.0, 50.0, out.link.other_losses_db, "dB");
  // An epoch must hold one PRS slot per cell (checked again in parse_cells).
  if (1.0 / out.epoch_hz < out.numerology.slot_s())
    throw config::ConfigError(r.where("epoch_hz") + ": shorter than one slot");
  r.check_unknown();
  return out;
}

std::vector<CellConfig> parse_cells(const config::Node& root, const RadioConfig& radio) {
  std::vector<CellConfig> cells;
  std::set<uint32_t> ids, nids, slots;
  const auto list = root.list("cells");
  const double epoch_slots = 1.0 / radio.epoch_hz / radio.numerology.slot_s();
  for (std::size_t i = 0; i < list.size(); ++i) {
    const config::Node& c = list[i];
    CellConfig cell;
    cell.gnb_id = static_cast<uint32_t>(c.integer("id", 0, 1 << 30));
    const auto xy = c.numbers("position_m", 2, -1e5, 1e5, "m");
    const double h = c.number("height_m", 1.0, 300.0, cell.p_GinW.z(), "m");
    cell.p_GinW = Eigen::Vector3d(xy[0], xy[1], h);
    cell.n_id = static_cast<uint32_t>(c.integer("n_id", 0, 4095));
    cell.slot_offset = static_cast<uint32_t>(c.integer("slot_offset", 0, 10239, static_cast<int64_t>(i)));
    cell.tx_power_dbm = c.number("tx_power_dbm", -30.0, 80.0, radio.link.tx_power_dbm, "dBm");
    cell.antenna_gain_dbi = c.number("antenna_gain_dbi", -10.0, 40.0, radio.link.tx_antenna_gain_dbi, "dBi");
    if (!ids.insert(cell.gnb_id).second) throw config::ConfigError(c.where("id") + ": duplicate gNB id");
    if (!nids.insert(cell.n_id).second) throw config::ConfigError(c.where("n_id") + ": duplicate PRS n_ID");
    if (!slots.insert(cell.slot_offset).second)
      throw config::ConfigError(c.where("slot_offset") + ": two cells in one slot (the paper mutes the others)");
    if (static_cast<double>(cell.slot_offset) + 1.0 > epoch_slots)
      throw config::ConfigError(c.where("slot_offset") + ": beyond the epoch (" +
                                std::to_string(static_cast<int>(epoch_slots)) + " slots)");
    c.check_unknown();
    cells.push_back(cell);
  }
  if (cells.empty()) throw config::ConfigError(root.where("cells") + ": no cells");
  return cells;
}

namespace {
int64_t slot_ns(const RadioConfig& radio) { return int64_t{1000000} >> radio.numerology.mu; }
}  // namespace

uint32_t prs_slot(const RadioConfig& radio, const CellConfig& cell, int64_t epoch_stamp_ns) {
  const int64_t s = epoch_stamp_ns / slot_ns(radio) + cell.slot_offset;
  return static_cast<uint32_t>(s % radio.numerology.slots_per_frame());
}

int64_t prs_slot_stamp_ns(const RadioConfig& radio, const CellConfig& cell, int64_t epoch_stamp_ns) {
  const int64_t first = epoch_stamp_ns / slot_ns(radio);
  return (first + cell.slot_offset) * slot_ns(radio);
}

}  // namespace nr5g::radio
