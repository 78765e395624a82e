// Turns the 200 Hz ground-truth stream into PRS epochs: every epoch stamp
// k·period that the stream passes yields the UE antenna position at exactly
// that stamp (linear interpolation between the two truth samples around it;
// the robot moves < 5 mm in 5 ms) plus the base pose. With slot lags (each
// gNB's PRS slot after the epoch stamp, slot_geometry: slot) the epoch waits
// until the truth has passed its last slot and carries the antenna position
// at every slot too, so an epoch whose last slot lies after the truth's last
// sample (at most the final epoch of a run) is not emitted. Shared by the
// gnb_emulator service and the batch runner.
#pragma once

#include <cstdint>
#include <deque>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "nr5g/radio/cells.hpp"
#include "nr5g/radio/observation.hpp"

namespace nr5g::gnb_emulator {

struct BasePose {
  int64_t stamp_ns = 0;
  Eigen::Vector3d p_BinW = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_BtoW = Eigen::Quaterniond::Identity();
};

struct EpochPose {
  int64_t epoch_index = 0;
  int64_t stamp_ns = 0;
  Eigen::Vector3d p_AinW = Eigen::Vector3d::Zero();  // UE antenna
  Eigen::Vector3d p_BinW = Eigen::Vector3d::Zero();
  /// The antenna at each slot stamp stamp_ns + lag (one per lag; empty
  /// without lags).
  std::vector<Eigen::Vector3d> p_AinW_slot;
};

class EpochScheduler {
 public:
  /// `p_AinB`: the UE antenna lever arm in the base frame; `slot_lags_ns`:
  /// per gNB, its PRS slot's offset after the epoch stamp (empty: none).
  EpochScheduler(int64_t period_ns, const Eigen::Vector3d& p_AinB, std::vector<int64_t> slot_lags_ns = {});
  /// Epochs whose stamps lie in (previous sample, this sample]; the first
  /// sample yields the epoch at its own stamp when that is on the grid.
  /// Samples that do not move forward in time yield nothing.
  std::vector<EpochPose> feed(const BasePose& pose);

 private:
  int64_t period_ns_;
  Eigen::Vector3d p_AinB_;
  std::vector<int64_t> lags_ns_;
  int64_t max_lag_ns_ = 0;
  std::deque<BasePose> history_;  // the samples from the one at or before the next epoch on
  int64_t next_index_ = 0;
};

/// The ranging and position bounds of one epoch, from the emulator's truth
/// (the SNR actually delivered), evaluated at the true antenna position:
/// every accuracy figure is reported beside this limit.
struct EpochBound {
  int64_t epoch_index = 0;
  int64_t stamp_ns = 0;
  std::vector<uint32_t> gnb_ids;
  std::vector<double> range_crlb_m;  // per gNB, single-path CRLB at the true output SNR
  std::vector<double> snr_out_db;
  std::vector<bool> nlos_random;  // per gNB: a stochastic NLoS link (drawn log-normal first-path excess)
  double peb_m = 0.0;             // sqrt(tr J^-1), ToA, z free
  double heb_m = 0.0;             // horizontal part
  bool observable = false;
};

EpochBound epoch_bound(const EpochPose& epoch, const std::vector<radio::PrsObservation>& observations,
                       const std::vector<radio::CellConfig>& cells);

}  // namespace nr5g::gnb_emulator
