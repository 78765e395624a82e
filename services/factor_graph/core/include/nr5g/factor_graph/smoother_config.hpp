// The fixed-lag smoother's configuration (the scenario's `factor_graph`
// section), shared by the smoother's pieces (smoother.hpp). Keys and their
// meaning: docs/estimation.md, docs/configuration.md.
#pragma once

#include <Eigen/Core>

#include "nr5g/common/config.hpp"
#include "nr5g/nav/counters.hpp"
#include "nr5g/nav/ekf_config.hpp"
#include "nr5g/nav/imu_noise.hpp"
#include "nr5g/nav/measurements.hpp"
#include "nr5g/nav/nlos_weighting.hpp"

namespace nr5g::factor_graph {

using nav::Counters;
using nav::PoseWithCov;
using nav::PositionFix;
using nav::RangeEpoch;

enum class Coupling { Tight, Loose };
enum class RssiPolicy { Weighted, Swap };
enum class RobustLoss { None, Huber, Cauchy };

/// The receiver's NLoS score in the range factors (docs/estimation.md,
/// "NLoS mixture"): each range with a score is a max-mixture of LoS and a
/// late NLoS first path, N(excess_mean_m, excess_sigma_m²) metres long. The
/// smoother's own model of the excess, set on tuning drops; never the
/// emulator's `channel:`.
struct NlosMixtureConfig {
  bool enabled = false;
  double excess_mean_m = 15.0;
  double excess_sigma_m = 20.0;
};

struct SmootherConfig {
  nav::ImuNoise imu;
  NlosMixtureConfig nlos_mixture;
  nav::NlosWeighting nlos_weighting;  ///< the NLoS score as one Gaussian per range (nlos_weighting.hpp)
  Eigen::Vector3d p_AinB{0.0, 0.0, 1.0};
  Coupling coupling = Coupling::Tight;  ///< default: ranges; paper: position fixes
  RssiPolicy rssi_policy = RssiPolicy::Weighted;
  int window_size = 10;    ///< keyframes in the window
  int max_iterations = 5;  ///< Levenberg-Marquardt iterations per keyframe
  RobustLoss robust_loss = RobustLoss::Huber;
  double robust_scale = 3.0;  ///< in sigmas of the whitened residual
  bool use_odometry = true;
  bool nonholonomic = true;
  double nonholonomic_sigma_mps = 0.05;
  double odom_sigma_scale = 1.0;
  double odom_max_age_s = 0.05;          ///< odometry older than this is not attached
  double odom_period_s = 0.2;            ///< at most one odometry factor per period (slip is correlated)
  double coast_after_s = 0.5;            ///< no radio for this long: coasting
  double coast_keyframe_period_s = 0.2;  ///< keyframes while coasting
  double max_imu_gap_s = 1.0;
  double gap_noise_scale = 30.0;
  double rssi_max_dt_s = 0.2;
  double rssi_gate_probability = 0.999;
  /// EKF running with a heading before the first keyframe (2.0: same accuracy, resumes 1.5 s later)
  double init_settle_s = 0.5;
  /// inflates the EKF covariance of the first prior (1: as the start-up EKF reports it)
  double prior_sigma_scale = 1.0;
  double mlat_antenna_z_m = 1.0;  ///< antenna height prior of the start-up multilateration
  double mlat_antenna_z_sigma_m = 2.0;
  nav::EkfConfig init_ekf;  ///< the start-up filter (imu, lever arm shared)
};

/// Reads the `factor_graph` section (all keys optional, check_unknown on it).
SmootherConfig parse_smoother_config(const config::Node& scenario_root);

}  // namespace nr5g::factor_graph
