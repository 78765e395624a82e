// The rem_mapper node: the BEB's policies around RemMapper, for the DDS
// shell and the batch runner alike. Each measurement epoch's valid RSSI
// values go into the map at the FEB's pose and give the RSSI pose; the
// paper's tracker (GA + EKF) gets its IMU and odometry in stamp order and,
// with a tracker hold, only up to each epoch's stamp before that epoch (so
// its fix never needs a replay, whatever order the streams arrive in).
#pragma once

#include <cstdint>
#include <functional>
#include <variant>

#include "nr5g/common/hold_queue.hpp"
#include "nr5g/radio/measurements.hpp"
#include "nr5g/rem_mapper/rem_mapper.hpp"

namespace nr5g::rem_mapper {

class RemNode {
 public:
  struct Sink {
    std::function<void(const RssiFix&)> rssi_pose;  ///< nr5g/rssi_pose (ok fixes only)
  };

  /// `tracker_hold_ns`: how far the tracker's IMU and odometry may be held
  /// for the epochs (0: each goes in at once, in arrival order).
  RemNode(const RemConfig& cfg, const radio::RadioConfig& radio, const std::vector<radio::CellConfig>& cells,
          const nav::EkfConfig& ekf, const Eigen::Vector3d& p_AinB, uint64_t seed, time::Ns tracker_hold_ns, Sink sink);

  /// The paper's tracker runs: it needs IMU and odometry.
  bool tracks() const { return mapper_.config().profile == Profile::Paper; }
  void imu(const nav::ImuSample& s);
  void odom(const nav::OdomSample& s);
  void localization(time::Ns stamp, const Eigen::Vector3d& p_BinW, const Eigen::Quaterniond& q_BtoW) {
    mapper_.add_localization(stamp, p_BinW, q_BtoW);
  }
  /// One epoch. False: the map refused one of its samples (NaN, out of
  /// range, unknown gNB, outside the area); an epoch without a FEB pose yet
  /// is not bad input.
  bool measurements(const radio::MeasurementEpoch& e);
  /// End of input: the tracker's held samples go in.
  void drain();

  RemMapper& mapper() { return mapper_; }
  const RemMapper& mapper() const { return mapper_; }
  uint64_t poses() const { return poses_; }

 private:
  using Clock = std::variant<nav::ImuSample, nav::OdomSample>;
  void feed(const Clock& c);

  RemMapper mapper_;
  time::HoldQueue<Clock> clocks_;
  Sink sink_;
  uint64_t poses_ = 0;
};

}  // namespace nr5g::rem_mapper
