// factor_graph: the paper's Front-End Block (sec. 3.3) as a Ceres fixed-lag
// smoother. Keyframes at the 5G epochs hold R (SO(3) manifold), p, v and the
// IMU biases (and a clock bias in TDoA mode); IMU preintegration factors link
// them; range factors (tight, `default`) or position factors (loose, the
// paper's NR5G factor), wheel-odometry and RSSI pose factors attach to them;
// keyframes leaving the window are marginalised into a prior. The newest
// keyframe, propagated with every IMU sample, is the 200 Hz output.
// Deterministic, single-threaded, no DDS. Design: docs/estimation.md.
#pragma once

#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <ceres/problem.h>
#include <Eigen/Core>

#include "nr5g/common/config.hpp"
#include "nr5g/common/time.hpp"
#include "nr5g/factor_graph/marginalizer.hpp"
#include "nr5g/factor_graph/so3_manifold.hpp"
#include "nr5g/nav/counters.hpp"
#include "nr5g/nav/ekf.hpp"
#include "nr5g/nav/replay_ekf.hpp"
#include "nr5g/nav/measurements.hpp"
#include "nr5g/nav/validate.hpp"
#include "nr5g/nav/nav_state.hpp"
#include "nr5g/nav/samples.hpp"

namespace nr5g::factor_graph {

using nav::Counters;
using nav::PoseWithCov;
using nav::PositionFix;
using nav::RangeEpoch;

enum class Coupling { Tight, Loose };
enum class RssiPolicy { Weighted, Swap };
enum class RobustLoss { None, Huber, Cauchy };

struct SmootherConfig {
  nav::ImuNoise imu;
  Eigen::Vector3d p_AinB{0.0, 0.0, 1.0};
  Coupling coupling = Coupling::Tight;        ///< default: ranges; paper: position fixes
  RssiPolicy rssi_policy = RssiPolicy::Weighted;
  int window_size = 10;                       ///< keyframes in the window
  int max_iterations = 5;                     ///< Levenberg-Marquardt iterations per keyframe
  RobustLoss robust_loss = RobustLoss::Huber;
  double robust_scale = 3.0;                  ///< in sigmas of the whitened residual
  bool use_odometry = true;
  bool nonholonomic = true;
  double nonholonomic_sigma_mps = 0.05;
  double odom_sigma_scale = 1.0;
  double odom_max_age_s = 0.05;               ///< odometry older than this is not attached
  double odom_period_s = 0.2;                 ///< at most one odometry factor per period (slip is correlated)
  double coast_after_s = 0.5;                 ///< no radio for this long: coasting
  double coast_keyframe_period_s = 0.2;       ///< keyframes while coasting
  double max_imu_gap_s = 1.0;
  double gap_noise_scale = 30.0;
  double rssi_max_dt_s = 0.2;
  double rssi_gate_probability = 0.999;
  double init_settle_s = 0.5;                 ///< EKF running with a heading before the first keyframe (2.0: same accuracy, resumes 1.5 s later)
  double prior_sigma_scale = 1.0;             ///< inflates the EKF covariance of the first prior (1: as the start-up EKF reports it)
  double mlat_antenna_z_m = 1.0;              ///< antenna height prior of the start-up multilateration
  double mlat_antenna_z_sigma_m = 2.0;
  nav::EkfConfig init_ekf;            ///< the start-up filter (imu, lever arm shared)
};

/// Reads the `factor_graph` section (all keys optional, check_unknown on it).
SmootherConfig parse_smoother_config(const config::Node& scenario_root);

/// An optimised keyframe state (the smoothed trajectory once it left the window).
struct KeyframeState {
  time::Ns stamp_ns = 0;
  nav::NavState x;
  double clock_bias_m = 0.0;
  bool coasting = false;
  nav::Mat15 cov = nav::Mat15::Identity();  ///< when it was the newest
};

/// Timing and size of the last keyframe update (benchmarks, logs).
struct UpdateStats {
  double solve_ms = 0.0;     ///< optimisation
  double total_ms = 0.0;     ///< keyframe creation to output reset
  int iterations = 0;
  int window = 0;
  double initial_cost = 0.0, final_cost = 0.0;
  bool usable = false;       ///< Ceres reported a usable solution
  uint64_t keyframes = 0;
};

class FixedLagSmoother {
 public:
  explicit FixedLagSmoother(const SmootherConfig& cfg);
  ~FixedLagSmoother();
  FixedLagSmoother(const FixedLagSmoother&) = delete;
  FixedLagSmoother& operator=(const FixedLagSmoother&) = delete;

  void add_imu(const nav::ImuSample& imu);
  void add_odom(const nav::OdomSample& odom);
  /// Tight coupling input (ignored in loose mode).
  void add_range_epoch(const RangeEpoch& epoch);
  /// Loose coupling input, the paper's NR5G factor (ignored in tight mode).
  void add_position_fix(const PositionFix& fix);
  /// RSSI pose of the BEB (base point, 2D or 3D).
  void add_rssi_pose(const PositionFix& pose);

  /// The newest keyframe propagated to the last IMU stamp, with covariance.
  PoseWithCov latest() const;
  bool initialised() const { return initialised_; }
  /// All keyframes: marginalised (final) ones, then the window's current estimates.
  std::vector<KeyframeState> history() const;
  /// Writes history() as TUM lines "t x y z qx qy qz qw" (t in seconds).
  bool write_tum(const std::string& path) const;
  const Counters& counters() const { return counters_; }
  const UpdateStats& last_update() const { return stats_; }
  const SmootherConfig& config() const { return cfg_; }
  std::size_t window_size() const { return window_.size(); }

 private:
  struct Keyframe;
  struct Radio {
    time::Ns stamp_ns = 0;
    bool is_range = true;
    RangeEpoch epoch;
    PositionFix fix;
  };
  void process_pending();
  void process_radio(const Radio& r);
  std::optional<PositionFix> multilaterate(const RangeEpoch& e) const;
  void start(const Radio& r);
  void add_keyframe(time::Ns t, const Radio* r);
  void attach_radio(Keyframe& kf, const Radio& r);
  void attach_rssi(Keyframe& kf, const Radio* r);
  void add_factor(Keyframe& owner, ceres::CostFunction* cost, ceres::LossFunction* loss,
                  std::vector<double*> blocks);
  void marginalize_oldest();
  void solve_and_publish(time::Ns t);
  void reset_output(time::Ns t);
  nav::ImuSample imu_at(time::Ns t) const;
  nav::NavState nav_of(const Keyframe& kf) const;
  ceres::LossFunction* make_loss() const;

  SmootherConfig cfg_;
  So3Manifold so3_;
  std::unique_ptr<ceres::Problem> problem_;
  std::deque<std::unique_ptr<Keyframe>> window_;
  std::vector<KeyframeState> history_;
  nav::ReplayEkf ekf_;  ///< the start-up filter: late fixes at their stamp
  bool initialised_ = false;
  time::Ns heading_since_ns_ = -1;
  std::deque<nav::ImuSample> imu_buf_;
  std::deque<Radio> pending_;
  std::deque<PositionFix> rssi_;
  std::optional<nav::OdomSample> last_odom_;
  time::Ns last_odom_factor_ns_ = -1;
  time::Ns last_imu_ns_ = -1;
  nav::StampOrder odom_order_, range_order_, fix_order_, rssi_order_;
  time::Ns last_radio_ns_ = -1;
  time::Ns last_radio_arrival_ns_ = -1;  ///< IMU time at which the last radio epoch was used
  std::optional<PositionFix> last_mlat_;
  // 200 Hz output
  nav::NavState out_x_;
  nav::Mat15 out_P_ = nav::Mat15::Identity();
  time::Ns out_ns_ = 0;
  nav::ImuSample out_imu_;
  Counters counters_;
  UpdateStats stats_;
  double rssi_gate_[4] = {};
};

}  // namespace nr5g::factor_graph
