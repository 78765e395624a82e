// The radio-inertial posterior Cramér–Rao bound (PCRB) of a run: the error
// covariance of the best causal estimator of the robot's state that uses the
// IMU and every gNB's ToA range, evaluated along the true trajectory
// (docs/evaluation.md, "PCRB"). It is to localization what the per-epoch HEB
// of bound.csv is to the 5G fixes.
//
// Model (the simulator's truth model, not an estimator's configuration):
// - state: the 15-dof error state of pose_fusion (attitude, position,
//   velocity, gyro and accelerometer biases), plus the nuisance states of
//   the world's timing and channel errors where the scenario has them:
//   per gNB a static range offset and a Gauss–Markov drift (sync error and
//   Tx TEG); the UE clock's two states (offset, frequency) and one constant
//   common offset (its static part and the UE's Rx TEG); per gNB the 3D
//   survey error of its announced position; per gNB the NLoS first-path
//   excess, a bias correlated over distance that enters the ranges of the
//   epochs bound.csv marks NLoS;
// - propagation: the IMU at its rate with robot_sim's white-noise and
//   bias random-walk densities, linearised at the true attitude, specific
//   force and rate (nav::error_transition / process_noise);
// - measurements: at each bound.csv epoch, per gNB with a finite CRLB, the
//   range to the UE antenna (lever arm p_AinB) with σ = that CRLB; and the
//   wheel odometry's body velocity (PcrbModel::use_odometry).
// - prior: biases at robot_sim's turn-on σ, nuisance states at their
//   model's σ, position, velocity and attitude effectively unknown.
// The recursion is the Kalman covariance recursion with the Jacobians taken at
// the truth: for additive Gaussian noise this is the PCRB of Tichavský et al.
// (1998) for this trajectory. The log-normal NLoS excess enters as the
// Gaussian of the same Fisher information (nlos_shift_sigma), and which link
// is NLoS is known to the bound (genie-aided). Not modelled: the wheel rates
// (our estimators do not use them) and multipath (the ToA CRLB is
// single-path).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "nr5g/common/scenario.hpp"
#include "nr5g/common/time.hpp"
#include "nr5g/robot_sim/config.hpp"

namespace nr5g::eval {

/// One bound.csv epoch: its stamp and the per-gNB range CRLB (finite ones).
struct RangeBoundEpoch {
  time::Ns stamp_ns = 0;
  std::vector<std::pair<uint32_t, double>> sigma_m;  ///< (gNB id, range σ)
  std::vector<uint32_t> nlos_ids;                    ///< gNBs whose link is stochastic NLoS (nlos_gnb<ID> = 1)
};

/// Reads stamp_s, every crlb_m_gnb<ID> column and the nlos_gnb<ID> columns
/// (optional: a file without them is all LoS) of bound.csv. Throws
/// std::runtime_error naming the file when stamp_s or all CRLB columns are
/// missing, or a stamp is not finite.
std::vector<RangeBoundEpoch> read_range_bounds(const std::string& bound_csv);

struct PcrbModel {
  sim::RobotSimConfig sim;                  ///< trajectory and the IMU's truth noise
  std::map<uint32_t, Eigen::Vector3d> gnb;  ///< id -> antenna position in W
  Eigen::Vector3d p_AinB{0.0, 0.0, 1.0};
  double sync_static_sigma_m = 0.0;  ///< per-gNB constant range offset σ
  double sync_drift_sigma_m = 0.0;   ///< stationary σ of its Gauss–Markov drift
  double sync_drift_tau_s = 60.0;
  /// The UE clock (common to every range) in metres: c·(x, f) of
  /// gnb_emulator::UeClock, its transition over one IMU period and its
  /// stationary covariance. Off when clock_p0 is zero.
  Eigen::Matrix2d clock_phi = Eigen::Matrix2d::Identity();
  Eigen::Matrix2d clock_q = Eigen::Matrix2d::Zero();
  Eigen::Matrix2d clock_p0 = Eigen::Matrix2d::Zero();
  double common_static_sigma_m = 0.0;      ///< constant offset of every range (UE clock's b0 and Rx TEG)
  double survey_horizontal_sigma_m = 0.0;  ///< announced gNB position error, per axis
  double survey_vertical_sigma_m = 0.0;
  /// NLoS first-path excess of the epochs bound.csv marks NLoS: a bias per
  /// gNB, stationary σ (nlos_shift_sigma · c), correlation exp(−Δs/d) over
  /// the antenna's horizontal path length Δs. Off when the σ is zero.
  double nlos_excess_sigma_m = 0.0;
  double nlos_excess_correlation_m = 50.0;
  time::Ns end_ns = 0;  ///< last stamp (0: the trajectory's duration)
  /// Wheel-odometry body velocity at its rate: y, z with robot_sim's white
  /// noise (the truth has no lateral or vertical body velocity, so this is
  /// also what a non-holonomic constraint knows); x with the white noise and
  /// the slip scale's stationary σ |v_x| as if white (more information than
  /// the correlated slip gives: the bound stays a lower bound).
  bool use_odometry = true;
  // The prior: "unknown" for the navigation states (large against any error).
  double prior_position_sigma_m = 100.0;
  double prior_velocity_sigma_mps = 2.0;
  double prior_attitude_sigma_rad = 3.0;
};

// The model of a scenario (robot_sim, cells, channel sync error, lever arm,
// duration) is built from its parsed configuration: pipeline::pcrb_model().

/// The σ of the Gaussian with the Fisher information of a log-normal
/// location: for X = 10^(mu_lg + sigma_lg z), with σ = sigma_lg·ln 10,
/// J = e^{2σ² − 2μ}(1 + 1/σ²) (μ = mu_lg·ln 10), returned as 1/√J in X's
/// unit. It is the least variance a Gaussian prior with the same
/// information has: a bias with this prior bounds one drawn from X.
double nlos_shift_sigma(double mu_lg, double sigma_lg);

/// The bound at one IMU stamp (after that stamp's epoch, if any).
struct PcrbSample {
  time::Ns stamp_ns = 0;
  double base_xy_m = 0.0;     ///< sqrt(tr Cov(p_B,xy)): 2D RMSE bound at the base
  double antenna_xy_m = 0.0;  ///< same at the antenna p_B + R p_AinB
  double tilt_rad = 0.0;      ///< sqrt(Cov(roll) + Cov(pitch)) in W (lever arm's horizontal error / |lever|)
  double yaw_rad = 0.0;
};

/// The recursion over the trajectory at the IMU rate; epochs in stamp order.
std::vector<PcrbSample> radio_inertial_pcrb(const PcrbModel& model, const std::vector<RangeBoundEpoch>& epochs);

void write_pcrb_csv(const std::string& path, const std::vector<PcrbSample>& samples);
/// Throws std::runtime_error naming the file on a missing column.
std::vector<PcrbSample> read_pcrb_csv(const std::string& path);

struct PcrbStats {
  std::size_t samples = 0;
  double base_rms_m = 0.0;  ///< sqrt(mean base_xy^2): the RMSE bound over the span
  double antenna_rms_m = 0.0;
};
/// Samples whose heading bound is above this are not scored: before the
/// heading is known (the robot standing still at the start) the bound is the
/// linearisation of a 3 rad yaw σ, e.g. 46 mm at the base for a 15 mrad
/// terrain tilt, which no estimator's first-order error means.
constexpr double kPcrbMaxYawRad = 0.1;
/// Over stamps in [t_from, t_to] with yaw_rad <= kPcrbMaxYawRad; NaN figures
/// when no sample qualifies.
PcrbStats pcrb_rms(const std::vector<PcrbSample>& s, time::Ns t_from = INT64_MIN, time::Ns t_to = INT64_MAX);

/// <run>/<scenario>/bound.csv -> <run>/<scenario>/pcrb.csv. Returns the
/// sample count; throws (naming the file) when bound.csv is unreadable.
std::size_t write_pcrb(const std::string& run_dir, const std::string& scenario_name, PcrbModel model);

}  // namespace nr5g::eval
