#include "nr5g/gnb_emulator/gnb_node.hpp"

#include <random>
#include <stdexcept>

namespace nr5g::gnb_emulator {
namespace {

/// Each cell's PRS slot after the epoch stamp, when the scenario emulates
/// each gNB at its own slot (otherwise none: one position per epoch).
std::vector<int64_t> slot_lags(const radio::RadioConfig& radio, const std::vector<radio::CellConfig>& cells,
                               const ChannelConfig& channel) {
  std::vector<int64_t> lags;
  if (channel.timing.slot_geometry != SlotGeometry::Slot) return lags;
  for (const auto& c : cells) lags.push_back(radio::prs_slot_stamp_ns(radio, c, 0));
  return lags;
}

}  // namespace

Eigen::Vector3d pru_true_position(const PruSite& site, const PruTruthConfig& truth, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::Vector3d p = site.p_surveyed;
  p.x() += truth.survey_horizontal_sigma_m * n01(rng);
  p.y() += truth.survey_horizontal_sigma_m * n01(rng);
  p.z() += truth.survey_vertical_sigma_m * n01(rng);
  return p;
}

GnbNode::GnbNode(const radio::RadioConfig& radio, const std::vector<radio::CellConfig>& cells,
                 const ChannelConfig& channel, const Eigen::Vector3d& p_AinB, Sink sink, std::optional<PruSite> pru)
    : cells_(cells),
      announced_(surveyed_cells(cells, channel.timing, channel.seed ^ 0x5e7e1ull)),
      emulator_(radio, cells, channel),
      scheduler_(emulator_.epoch_period_ns(), p_AinB, slot_lags(radio, cells, channel)),
      sink_(std::move(sink)),
      pru_(std::move(pru)) {
  if (pru_) {
    if (pru_->every_n_epochs < 1) throw std::invalid_argument("GnbNode: the PRU's every_n_epochs must be >= 1");
    pru_true_ = gnb_emulator::pru_true_position(*pru_, channel.pru, channel.seed ^ (0x9e3ull << 32) ^ pru_->id);
    emulator_.add_pru(pru_->id, pru_true_);
  }
}

void GnbNode::ground_truth(const BasePose& pose) {
  for (const auto& e : scheduler_.feed(pose)) {
    NetworkEpoch out;
    out.pose = e;
    out.observations =
        emulator_.epoch(e.epoch_index, e.stamp_ns, e.p_AinW, e.p_AinW_slot.empty() ? nullptr : &e.p_AinW_slot);
    out.bound = epoch_bound(e, out.observations, cells_);
    if (pru_ && e.epoch_index % pru_->every_n_epochs == 0)
      out.pru_observations = emulator_.pru_epoch(e.epoch_index, e.stamp_ns);
    out.sync_tx_s.reserve(cells_.size());
    for (std::size_t i = 0; i < cells_.size(); ++i)
      out.sync_tx_s.push_back(emulator_.sync_error_s(i) + emulator_.tx_teg_s(i));
    ++epochs_;
    if (sink_.epoch) sink_.epoch(out);
  }
}

}  // namespace nr5g::gnb_emulator
