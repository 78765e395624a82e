// The kernel's INS EKF (pose_fusion runs it): an error-state EKF in the role of the paper's robot_localization
// EKF (sec. 3.2), with IMU bias states. Predict with every IMU sample; update
// with 5G position fixes (their covariance), wheel-odometry body velocity
// (non-holonomic option) and the gravity direction of a 6-axis IMU; chi^2
// gating; heading initialised from the motion; a 2D mode; a health state
// (initialising / ok / coasting / diverged) and a full re-initialisation from
// the fixes when they are rejected for good. Late inputs: ReplayEkf
// (replay_ekf.hpp) wraps this filter and applies them at their own stamp.
// Design and maths: docs/estimation.md ("EKF").
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "nr5g/common/time.hpp"
#include "nr5g/nav/counters.hpp"
#include "nr5g/nav/ekf_config.hpp"
#include "nr5g/nav/imu_noise.hpp"
#include "nr5g/nav/measurements.hpp"
#include "nr5g/nav/nav_state.hpp"
#include "nr5g/nav/samples.hpp"
#include "nr5g/nav/validate.hpp"

namespace nr5g::nav {

/// What the filter's output is good for (docs/estimation.md, "Health").
enum class EkfHealth : uint8_t {
  Initialising,  ///< no fix yet, or the heading not yet known (position valid, yaw not)
  Ok,
  Coasting,  ///< no fix accepted for longer than coast_after_s
  Diverged,  ///< position sigma above diverged_sigma_m, or the fixes gated for good: not valid
};
const char* to_string(EkfHealth h);

class Ekf {
 public:
  explicit Ekf(const EkfConfig& cfg);

  /// Predict to the sample's stamp (the first samples level the filter).
  void process_imu(const nav::ImuSample& imu);
  /// Position update (antenna or base, full covariance).
  void process_fix(const PositionFix& fix);
  /// Body-velocity update (and zero-velocity while still before heading init).
  void process_odom(const nav::OdomSample& odom);

  /// The state at the last IMU stamp; valid once a fix initialised it and
  /// while not Diverged; coasting while Coasting.
  PoseWithCov state() const;
  EkfHealth health() const;
  /// Why the health is what it is ("no fix accepted for 3.1 s", ...).
  std::string health_reason() const;
  const NavState& nav() const { return x_; }
  const Mat15& covariance() const { return P_; }
  time::Ns stamp_ns() const { return stamp_ns_; }
  bool initialised() const { return initialised_; }
  bool heading_initialised() const { return heading_initialised_; }
  const Counters& counters() const { return counters_; }
  const EkfConfig& config() const { return cfg_; }

  /// Sets the full state and covariance (tests, and the smoother's recovery).
  void reset(time::Ns stamp_ns, const NavState& x, const Mat15& P, bool heading_known);

 private:
  /// The one update routine: chi^2 gate, Joseph-form update, error injection.
  /// Returns false when gated.
  /// consider_tilt_and_biases: the attitude (yaw included; it is reset by the
  /// heading initialisation) and the biases are consider states (Schmidt):
  /// their gain rows are zero, and the Joseph form keeps the covariance exact
  /// for that gain. Used by the fix and 2D updates before the heading is
  /// initialised (docs/estimation.md, "Heading initialisation").
  bool update(const Eigen::VectorXd& r, const Eigen::MatrixXd& H, const Eigen::MatrixXd& R, Stream stream,
              bool gate = true, bool consider_tilt_and_biases = false);
  /// First initialisation (level from the averaged specific force) or, with
  /// reinit, the re-initialisation after the fixes were gated for good
  /// (roll/pitch kept, everything else from the prior and the fix).
  void initialise_from_fix(const PositionFix& fix, bool reinit = false);
  /// The consecutive gated fixes lie on one straight-line track within the gate.
  bool rejected_fixes_agree() const;
  /// Position onto the fix, its correlations cut (the first recovery step).
  void reanchor_on_fix(const PositionFix& fix, double dt);
  double horizontal_sigma_m() const;
  void try_heading_init(const PositionFix& fix);
  void apply_odom(const nav::OdomSample& odom);
  void apply_pending_odom();  ///< those whose stamp the prediction reached
  void apply_two_d();

  EkfConfig cfg_;
  NavState x_;
  Mat15 P_ = Mat15::Identity();
  time::Ns stamp_ns_ = 0;
  bool have_imu_ = false;
  nav::ImuSample last_imu_;
  Eigen::Vector3d level_sum_ = Eigen::Vector3d::Zero();
  int level_count_ = 0;
  bool initialised_ = false;
  bool heading_initialised_ = false;
  StampOrder fix_order_, odom_order_;
  time::Ns last_odom_update_ns_ = -1;
  time::Ns last_gravity_ns_ = -1;
  int consecutive_fix_rejects_ = 0;
  int rejects_since_accept_ = 0;        ///< gated fixes since the last accepted one (re-anchoring does not reset it)
  bool reanchored_ = false;             ///< re-anchored since the last accepted fix: next time re-initialise
  time::Ns last_accepted_fix_ns_ = -1;  ///< stamp of the last fix that updated (or initialised) the state
  struct Rejected {
    double t;
    Eigen::Vector3d p;
    Eigen::Matrix3d cov;
    int m;
  };
  std::deque<Rejected> rejected_;  ///< the current run of consecutive gated fixes
  double odom_vx_ = 0.0;
  double odom_wz_ = 0.0;
  /// Gyro integral and time while the wheels say still (the zero-rate update).
  Eigen::Vector3d rest_w_sum_ = Eigen::Vector3d::Zero();
  double rest_w_time_s_ = 0.0;
  double odom_sigma_ = 0.05;
  /// Odometry stamped after the filter's time (it arrived before the IMU
  /// samples of its time): applied when the prediction reaches its stamp.
  std::deque<nav::OdomSample> pending_odom_;
  /// Dead-reckoned base track (integral of v_x along the gyro heading), for
  /// the heading fit: the true track is p0 + R(theta) * dr in W.
  Eigen::Vector2d dr_xy_ = Eigen::Vector2d::Zero();
  time::Ns last_odom_apply_ns_ = -1;
  /// Integral of the bias-corrected body z rate (relative heading).
  double gyro_heading_rad_ = 0.0;
  struct Pt {
    double t;
    Eigen::Vector2d xy;
    Eigen::Vector2d dr;  ///< dead-reckoned position of the fix's point
    double var;          ///< reported variance per horizontal axis
  };
  std::deque<Pt> heading_track_;
  double gate_thresh_[7] = {};
  Counters counters_;
};

}  // namespace nr5g::nav
