// The factor_graph node: the FEB's policies around FixedLagSmoother, for the
// DDS shell and the batch runner alike. It knows the gNB positions from the
// cell announcements, takes the radio input its coupling uses (tight: the
// usable ranges of each measurement epoch; loose: the EKF pose, one per 5G
// epoch, the paper's NR5G factor), the RSSI pose, IMU and odometry, hands
// out one localization per IMU sample once initialised, and reports when
// it starts and stops coasting without radio.
#pragma once

#include <cstdint>
#include <functional>
#include <map>

#include "nr5g/factor_graph/smoother.hpp"
#include "nr5g/radio/measurements.hpp"

namespace nr5g::factor_graph {

class FactorGraphNode {
 public:
  struct Sink {
    std::function<void(const nav::PoseWithCov&)> localization;  ///< nr5g/localization, one per IMU sample
    /// Coasting (no radio) began (true) or ended (false) at `t_ns`.
    std::function<void(bool coasting, time::Ns t_ns)> coasting;
  };

  /// `epoch_ns`: the 5G epoch period; `tdoa`: the ranges carry a common clock bias.
  FactorGraphNode(const SmootherConfig& cfg, time::Ns epoch_ns, bool tdoa, Sink sink);

  bool loose() const { return loose_; }
  /// A gNB's position (cell announcement).
  void cell(uint32_t gnb_id, const Eigen::Vector3d& p_GinW) { p_GinW_[gnb_id] = p_GinW; }

  /// Propagates and hands out the localization; false (nothing handed out)
  /// when the smoother's gate refused the sample: an output is always a new stamp.
  bool imu(const nav::ImuSample& s);
  void odom(const nav::OdomSample& s) { smoother_.add_odom(s); }
  /// Tight coupling: the epoch's usable ranges (valid, gNB known) go into
  /// the graph. False: the epoch has none (a reject). Loose: ignored (true).
  bool measurements(const radio::MeasurementEpoch& e);
  /// Loose coupling: the EKF pose of the base; the first one of each 5G
  /// epoch goes into the graph. Tight: ignored.
  void ue_pose(const nav::PositionFix& f);
  void rssi_pose(const nav::PositionFix& f) { smoother_.add_rssi_pose(f); }

  const FixedLagSmoother& smoother() const { return smoother_; }
  uint64_t published() const { return published_; }

 private:
  FixedLagSmoother smoother_;
  time::Ns epoch_ns_;
  bool tdoa_, loose_;
  Sink sink_;
  std::map<uint32_t, Eigen::Vector3d> p_GinW_;
  time::Ns next_fix_ns_ = 0;
  bool coasting_ = false;
  uint64_t published_ = 0;
};

}  // namespace nr5g::factor_graph
