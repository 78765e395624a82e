// Synthetic paper-like data for the estimator tests: robot_sim's trajectory,
// noisy (or ideal) IMU and wheel odometry, and ToA ranges from the five gNBs
// of the paper's field to the UE antenna (p_AinB = (0, 0, 1) m) at 25 Hz.
#pragma once

#include <cstdint>
#include <functional>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "nr5g/nav/measurements.hpp"
#include "nr5g/robot_sim/config.hpp"
#include "nr5g/robot_sim/sim_source.hpp"
#include "nr5g/robot_sim/trajectory.hpp"

namespace nr5g::test {

inline std::vector<Eigen::Vector3d> paper_gnbs() {
  return {{800, -800, 25}, {-800, -800, 25}, {1000, 0, 25}, {-700, 700, 25}, {300, 900, 25}};
}

struct SynthOptions {
  uint64_t seed = 1;
  double duration_s = 30.0;
  double range_sigma_m = 0.05;
  double radio_rate_hz = 25.0;
  bool imu_noise = true;
  bool odom_noise = true;
  Eigen::Vector3d p_AinB{0.0, 0.0, 1.0};
  double outage_start_s = -1.0;  ///< no radio in [start, start + length)
  double outage_length_s = 0.0;
};

struct SynthSink {
  std::function<void(const sim::TruthSample&)> truth;
  std::function<void(const nav::ImuSample&)> imu;
  std::function<void(const nav::OdomSample&)> odom;
  /// The epoch and the truth antenna position.
  std::function<void(const nav::RangeEpoch&, const Eigen::Vector3d& p_AinW)> ranges;
};

/// A 5G fix of the antenna at `p_AinW`: white noise of 5 cm per horizontal
/// axis and 0.5 m vertically (the 5G geometry's poor z), honest covariance.
inline nav::PositionFix noisy_fix(time::Ns stamp_ns, const Eigen::Vector3d& p_AinW, std::mt19937_64& rng,
                                  std::normal_distribution<double>& n01) {
  nav::PositionFix f;
  f.stamp_ns = stamp_ns;
  f.p_inW = p_AinW + Eigen::Vector3d(0.05 * n01(rng), 0.05 * n01(rng), 0.5 * n01(rng));
  f.cov = Eigen::Vector3d(0.0025, 0.0025, 0.25).asDiagonal();
  return f;
}

/// Streams the events in time order (radio after the IMU sample of its stamp).
inline void run_synthetic(const SynthOptions& o, const SynthSink& sink) {
  sim::RobotSimConfig cfg;
  cfg.seed = o.seed;
  cfg.imu.noise = o.imu_noise;
  cfg.wheel_odom.noise = o.odom_noise;
  const sim::Trajectory traj(cfg);
  auto src = sim::make_sim_source(cfg);
  std::mt19937_64 rng(o.seed * 7919 + 13);
  std::normal_distribution<double> n01(0.0, 1.0);
  const auto gnbs = paper_gnbs();
  const time::Ns radio_period = time::from_sec(1.0 / o.radio_rate_hz);
  time::Ns next_radio = radio_period;
  const time::Ns end = time::from_sec(o.duration_s);
  auto emit_radio = [&](time::Ns upto) {
    while (next_radio <= upto && next_radio <= end) {
      const double ts = time::to_sec(next_radio);
      const bool out = o.outage_start_s >= 0 && ts >= o.outage_start_s && ts < o.outage_start_s + o.outage_length_s;
      const sim::TruthSample t = traj.at(next_radio);
      const Eigen::Vector3d pA = t.p_BinW + t.q_BtoW * o.p_AinB;
      if (!out && sink.ranges) {
        nav::RangeEpoch e;
        e.stamp_ns = next_radio;
        for (std::size_t g = 0; g < gnbs.size(); ++g) {
          nav::RangeMeasurement m;
          m.gnb_id = static_cast<uint32_t>(g);
          m.p_GinW = gnbs[g];
          m.sigma_m = o.range_sigma_m;
          m.range_m = (pA - gnbs[g]).norm() + o.range_sigma_m * n01(rng);
          e.ranges.push_back(m);
        }
        sink.ranges(e, pA);
      }
      next_radio += radio_period;
    }
  };
  while (auto ev = src->next()) {
    const time::Ns t = sim::stamp_of(*ev);
    if (t > end) break;
    if (const auto* s = std::get_if<sim::TruthSample>(&*ev)) {
      if (sink.truth) sink.truth(*s);
    } else if (const auto* i = std::get_if<nav::ImuSample>(&*ev)) {
      if (sink.imu) sink.imu(*i);
      emit_radio(t);
    } else if (const auto* d = std::get_if<nav::OdomSample>(&*ev)) {
      if (sink.odom) sink.odom(*d);
    }
  }
}

}  // namespace nr5g::test
