// The EKF's configuration (the scenario's `pose_fusion` section), apart from
// the filter (ekf.hpp) so that configuration-only code (run_config.hpp, the
// smoother's start-up filter settings) does not compile the filter's class.
#pragma once

#include <optional>

#include <Eigen/Core>

#include "nr5g/common/config.hpp"
#include "nr5g/nav/imu_noise.hpp"

namespace nr5g::nav {

struct EkfConfig {
  ImuNoise imu;
  Eigen::Vector3d p_AinB{0.0, 0.0, 1.0};  ///< UE antenna lever arm in B (m)
  double gate_probability = 0.999;        ///< chi^2 gate; 1 disables gating
  /// After this many consecutive gated fixes, if those fixes agree with
  /// each other (a straight-line track within the chi^2 gate), the whole
  /// state is re-initialised from the latest one (counted ForcedReset).
  int max_consecutive_fix_rejects = 10;
  /// ReplayEkf's replay window: fixes and odometry up to this much older
  /// than the latest IMU sample are applied at their own stamp (rewind and
  /// replay); older ones are TooOld. Not used by Ekf itself.
  double max_fix_latency_s = 1.5;
  /// Ekf on its own: a fix further than this from the state stamp is TooOld;
  /// closer ones are predicted back (or forward) to the state stamp.
  double max_fix_extrapolation_s = 0.2;
  /// ReplayEkf: one checkpoint (a copy of the filter) every this many IMU samples.
  int checkpoint_every_imu = 10;
  // Health (docs/estimation.md, "Health")
  double coast_after_s = 2.0;      ///< coasting: no fix accepted for longer (scenario time)
  double diverged_sigma_m = 10.0;  ///< diverged: horizontal position sigma above this
  /// diverged (output withheld): this many gated fixes since the last
  /// accepted one; recovery: re-anchor at max_consecutive_fix_rejects, full
  /// re-initialisation if that did not help
  int diverged_after_rejects = 5;
  // Wheel odometry
  bool use_odometry = true;
  bool nonholonomic = true;  ///< measure (v_x, 0, 0) instead of v_B
  double nonholonomic_sigma_mps = 0.05;
  double odom_sigma_scale = 1.0;  ///< multiplies the sample's v_sigma_mps
  /// Odometry updates at most this often: its slip error is correlated over
  /// seconds (robot_sim: OU, tau 10 s), so fusing every 50 Hz sample as white
  /// noise makes the filter overconfident.
  double odom_period_s = 0.2;
  // Gravity (roll/pitch) from the accelerometer
  bool use_gravity = true;
  double gravity_sigma_mps2 = 0.3;          ///< covers the robot's accelerations
  double gravity_max_deviation_mps2 = 0.3;  ///< use only when | |f| - g | below this
  double gravity_max_rate_radps = 0.2;      ///< and |w| below this
  double gravity_period_s = 0.1;
  /// and only while the wheels say (nearly) still: a centripetal or forward
  /// acceleration hardly changes |f| but tilts it, and it is correlated over
  /// seconds, so using it while moving makes roll/pitch overconfident.
  double gravity_max_speed_mps = 0.05;
  /// With the gravity update, at rest, the zero angular rate: the gyro's mean
  /// over the still time measures its bias (the z bias sets the heading's
  /// drift, which nothing else observes before the heading is known). At rest
  /// means the wheels' speed below gravity_max_speed_mps and their yaw rate
  /// below zero_rate_max_odom_rate_radps (a turn on the spot is not rest).
  bool use_zero_rate = true;
  double zero_rate_max_odom_rate_radps = 0.02;
  // Initialisation
  int level_samples = 20;  ///< IMU samples averaged for the initial roll/pitch
  /// yaw from the motion once that fit's sigma (noise from the reported
  /// covariance or the residuals, time correlation, odometry speed) is below this
  double heading_init_max_sigma_rad = 0.06;
  double heading_min_speed_mps = 0.2;     ///< fixes used only while odometry says moving
  double initial_yaw_sigma_rad = 3.0;     ///< until the heading is initialised
  double heading_min_sigma_rad = 0.03;    ///< floor of the motion heading's sigma (tilted lever arm, slip)
  std::optional<double> initial_yaw_rad;  ///< known start heading: no motion initialisation
  double initial_velocity_sigma_mps = 0.5;
  // Input validation
  double max_imu_gap_s = 1.0;     ///< larger gaps: hold the last sample, inflate noise
  double gap_noise_scale = 30.0;  ///< IMU noise multiplier across a gap
  // 2D mode: x, y from the fixes; z and v_z held by pseudo-measurements
  bool two_d_mode = false;
  double two_d_z_m = 0.0;
  double two_d_z_sigma_m = 0.5;
  double two_d_vz_sigma_mps = 0.1;
};

/// Reads the `pose_fusion` section of the scenario root (all keys optional;
/// check_unknown on the section). Throws config::ConfigError naming the key.
EkfConfig parse_ekf_config(const config::Node& scenario_root);

}  // namespace nr5g::nav
