#include "nr5g/nav/ekf.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Cholesky>

#include "nr5g/nav/chi2.hpp"
#include "nr5g/nav/measurement_models.hpp"
#include "nr5g/nav/so3.hpp"

namespace nr5g::nav {
namespace {

constexpr std::size_t kMaxPendingOdom = 50;  // 1 s of 50 Hz odometry

/// The fix point's offset from B, in W.
Eigen::Vector3d lever_W(const PositionFix& fix, const Eigen::Matrix3d& R_BtoW, const Eigen::Vector3d& p_AinB) {
  if (fix.point == FixPoint::Antenna) return R_BtoW * p_AinB;
  return Eigen::Vector3d::Zero();
}

}  // namespace

Ekf::Ekf(const EkfConfig& cfg) : cfg_(cfg) {
  for (int m = 1; m <= 6; ++m)
    gate_thresh_[m] =
        cfg_.gate_probability < 1.0 ? chi2_quantile(cfg_.gate_probability, static_cast<double>(m)) : 1e300;
}

void Ekf::reset(time::Ns stamp_ns, const NavState& x, const Mat15& P, bool heading_known) {
  x_ = x;
  P_ = P;
  stamp_ns_ = stamp_ns;
  initialised_ = true;
  heading_initialised_ = heading_known;
  heading_track_.clear();
  consecutive_fix_rejects_ = 0;
  rejects_since_accept_ = 0;
  reanchored_ = false;
  rejected_.clear();
  last_accepted_fix_ns_ = stamp_ns;  // the caller's state counts as fresh
}

void Ekf::process_imu(const nav::ImuSample& imu) {
  if (const auto why = invalid(imu)) {
    counters_.count(Stream::Imu, *why);
    return;
  }
  if (have_imu_ && imu.stamp_ns <= last_imu_.stamp_ns) {
    counters_.count(Stream::Imu, Reason::OutOfOrder);
    return;
  }
  counters_.accept(Stream::Imu);
  if (!initialised_) {
    // Before the first fix: average the specific force for the initial level.
    if (level_count_ < cfg_.level_samples) {
      level_sum_ += imu.f_B;
      ++level_count_;
    }
    last_imu_ = imu;
    have_imu_ = true;
    stamp_ns_ = imu.stamp_ns;
    apply_pending_odom();
    return;
  }
  const double dt = time::to_sec(imu.stamp_ns - last_imu_.stamp_ns);
  if (dt > cfg_.max_imu_gap_s) {
    // Gap policy: no data to integrate, so hold the last sample across the gap
    // with inflated noise; the radio updates that follow pull the state back.
    counters_.count(Stream::Imu, Reason::ImuGap);
    propagate(x_, &P_, last_imu_.f_B, last_imu_.w_B, last_imu_.f_B, last_imu_.w_B, dt, cfg_.imu, cfg_.gap_noise_scale);
  } else if (imu.stamp_ns > stamp_ns_) {
    propagate(x_, &P_, last_imu_.f_B, last_imu_.w_B, imu.f_B, imu.w_B, time::to_sec(imu.stamp_ns - stamp_ns_),
              cfg_.imu);
  }
  // relative heading for the heading initialisation's straight-track test
  gyro_heading_rad_ += (0.5 * (last_imu_.w_B + imu.w_B) - x_.b_g).z() * dt;
  last_imu_ = imu;
  stamp_ns_ = imu.stamp_ns;
  apply_pending_odom();

  if (cfg_.use_gravity &&
      (last_gravity_ns_ < 0 || time::to_sec(imu.stamp_ns - last_gravity_ns_) >= cfg_.gravity_period_s)) {
    last_gravity_ns_ = imu.stamp_ns;
    const Eigen::Vector3d f = imu.f_B - x_.b_a;
    if (std::fabs(f.norm() - gravity_W().norm()) < cfg_.gravity_max_deviation_mps2 &&
        (imu.w_B - x_.b_g).norm() < cfg_.gravity_max_rate_radps && std::fabs(odom_vx_) < cfg_.gravity_max_speed_mps) {
      const Linearized L = gravity_model(x_, imu.f_B, cfg_.gravity_sigma_mps2);
      update(L.r, L.H, L.R, Stream::Gravity);
    } else {
      counters_.count(Stream::Gravity, Reason::Dynamic);
    }
  }
}

void Ekf::initialise_from_fix(const PositionFix& fix, bool reinit) {
  Eigen::Vector2d rp;
  double yaw = cfg_.initial_yaw_rad.value_or(0.0);
  if (reinit) {
    // Roll and pitch come from gravity (updates at rest, the IMU), not from
    // the fixes, so they are the part of the state a fix disagreement does
    // not discredit; keep them (with the start-up sigma) and the yaw value
    // (with the no-heading sigma). Everything else restarts from the prior.
    rp = so3::roll_pitch_of(x_.R_BtoW);
    yaw = so3::yaw_of(x_.R_BtoW);
    heading_initialised_ = false;
  } else {
    const Eigen::Matrix3d level = level_count_ > 0
                                      ? so3::level_from_specific_force(level_sum_ / static_cast<double>(level_count_))
                                      : Eigen::Matrix3d::Identity();
    rp = so3::roll_pitch_of(level);
    heading_initialised_ = cfg_.initial_yaw_rad.has_value();
  }
  const double dt = time::to_sec(fix.stamp_ns - last_imu_.stamp_ns);  // <= 0: the fix is not ahead
  x_ = NavState{};
  x_.R_BtoW = so3::from_rpy(rp.x(), rp.y(), yaw);
  x_.p_BinW = fix.p_inW - lever_W(fix, x_.R_BtoW, cfg_.p_AinB);
  P_.setZero();
  const double s_rp = 0.03;
  const double s_y = heading_initialised_ ? 0.05 : cfg_.initial_yaw_sigma_rad;
  P_.block<3, 3>(kTh, kTh) = Eigen::Vector3d(s_rp * s_rp, s_rp * s_rp, s_y * s_y).asDiagonal();
  P_.block<3, 3>(kP, kP) = fix.cov;
  if (fix.planar) P_(kP + 2, kP + 2) = 1.0;
  P_.block<3, 3>(kP, kP) += Eigen::Matrix3d::Identity() * 1e-4;
  // The velocity is unknown: zero, with the prior sigma, and on a
  // re-initialisation also the wheel speed (its direction is not known),
  // which also covers the motion between the fix stamp and the state's.
  double sv2 = cfg_.initial_velocity_sigma_mps * cfg_.initial_velocity_sigma_mps;
  if (reinit) {
    sv2 += odom_vx_ * odom_vx_;
    P_.block<3, 3>(kP, kP) += Eigen::Matrix3d::Identity() * (odom_vx_ * dt) * (odom_vx_ * dt);
  }
  P_.block<3, 3>(kV, kV) = Eigen::Matrix3d::Identity() * sv2;
  const double sbg = cfg_.imu.gyroscope_bias_sigma0, sba = cfg_.imu.accelerometer_bias_sigma0;
  P_.block<3, 3>(kBg, kBg) = Eigen::Matrix3d::Identity() * sbg * sbg;
  P_.block<3, 3>(kBa, kBa) = Eigen::Matrix3d::Identity() * sba * sba;
  stamp_ns_ = last_imu_.stamp_ns;
  initialised_ = true;
  heading_track_.clear();
  consecutive_fix_rejects_ = 0;
  rejects_since_accept_ = 0;
  reanchored_ = false;
  rejected_.clear();
  last_accepted_fix_ns_ = fix.stamp_ns;
}

void Ekf::reanchor_on_fix(const PositionFix& fix, double dt) {
  const int m = fix.planar ? 2 : 3;
  const Eigen::Vector3d p_new = fix.p_inW - lever_W(fix, x_.R_BtoW, cfg_.p_AinB) - x_.v_BinW * dt;
  x_.p_BinW.head(m) = p_new.head(m);
  P_.block<3, 15>(kP, 0).setZero();
  P_.block<15, 3>(0, kP).setZero();
  P_.block<3, 3>(kP, kP) = Eigen::Matrix3d::Identity();
  P_.block(kP, kP, m, m) = fix.cov.topLeftCorner(m, m);
  consecutive_fix_rejects_ = 0;
  rejected_.clear();
}

bool Ekf::rejected_fixes_agree() const {
  // Random outliers scatter; fixes that are right while the filter is not
  // (a jump for good, a wrong heading, a drift) lie on one track. Fit
  // p(t) = a + b t per axis (the robot's motion over a few tenths of a
  // second is nearly straight) and gate the chi^2 of the residuals against
  // the fixes' own covariances, dof m (n - 2).
  const std::size_t n = rejected_.size();
  if (n < 3) return false;
  if (cfg_.gate_probability >= 1.0) return true;
  int m = 3;
  for (const auto& q : rejected_) m = std::min(m, q.m);
  double tm = 0.0;
  Eigen::Vector3d pm = Eigen::Vector3d::Zero();
  for (const auto& q : rejected_) {
    tm += q.t / static_cast<double>(n);
    pm += q.p / static_cast<double>(n);
  }
  double stt = 0.0;
  Eigen::Vector3d stp = Eigen::Vector3d::Zero();
  for (const auto& q : rejected_) {
    stt += (q.t - tm) * (q.t - tm);
    stp += (q.t - tm) * (q.p - pm);
  }
  const Eigen::Vector3d vel = stt > 0.0 ? Eigen::Vector3d(stp / stt) : Eigen::Vector3d::Zero();
  double chi2 = 0.0;
  for (const auto& q : rejected_) {
    const Eigen::VectorXd r = (q.p - pm - vel * (q.t - tm)).head(m);
    chi2 += r.dot(q.cov.topLeftCorner(m, m).ldlt().solve(r));
  }
  const double dof = static_cast<double>(m) * static_cast<double>(n - 2);
  return std::isfinite(chi2) && chi2 <= chi2_quantile(cfg_.gate_probability, dof);
}

double Ekf::horizontal_sigma_m() const {
  const double a = P_(kP, kP), b = P_(kP, kP + 1), d = P_(kP + 1, kP + 1);
  const double lmax = 0.5 * (a + d) + std::sqrt(0.25 * (a - d) * (a - d) + b * b);
  return std::sqrt(std::max(lmax, 0.0));
}

const char* to_string(EkfHealth h) {
  switch (h) {
    case EkfHealth::Initialising:
      return "initialising";
    case EkfHealth::Ok:
      return "ok";
    case EkfHealth::Coasting:
      return "coasting";
    case EkfHealth::Diverged:
      return "diverged";
  }
  return "?";
}

EkfHealth Ekf::health() const {
  if (!initialised_) return EkfHealth::Initialising;
  if (!std::isfinite(horizontal_sigma_m()) || horizontal_sigma_m() > cfg_.diverged_sigma_m ||
      rejects_since_accept_ >= cfg_.diverged_after_rejects || !x_.p_BinW.allFinite())
    return EkfHealth::Diverged;
  if (last_accepted_fix_ns_ < 0 || time::to_sec(stamp_ns_ - last_accepted_fix_ns_) > cfg_.coast_after_s)
    return EkfHealth::Coasting;
  if (!heading_initialised_) return EkfHealth::Initialising;
  return EkfHealth::Ok;
}

std::string Ekf::health_reason() const {
  char buf[160];
  switch (health()) {
    case EkfHealth::Initialising:
      return initialised_ ? "heading not yet initialised (waiting for straight motion)" : "no fix yet";
    case EkfHealth::Ok:
      return "";
    case EkfHealth::Coasting:
      std::snprintf(buf, sizeof buf, "coasting: no fix accepted for %.1f s",
                    last_accepted_fix_ns_ < 0 ? 0.0 : time::to_sec(stamp_ns_ - last_accepted_fix_ns_));
      return buf;
    case EkfHealth::Diverged:
      if (rejects_since_accept_ >= cfg_.diverged_after_rejects)
        std::snprintf(buf, sizeof buf, "diverged: %d consecutive fixes gated", rejects_since_accept_);
      else
        std::snprintf(buf, sizeof buf, "diverged: horizontal position sigma %.1f m > %.1f m", horizontal_sigma_m(),
                      cfg_.diverged_sigma_m);
      return buf;
  }
  return "";
}

void Ekf::try_heading_init(const PositionFix& fix) {
  // Heading from the direction of travel: while the wheels say "moving
  // forward", collect base positions; the least-squares velocity direction of
  // that track is the heading, taken once its own sigma is below
  // heading_init_max_sigma_rad (docs/estimation.md, "Heading initialisation").
  if (odom_vx_ < cfg_.heading_min_speed_mps) {
    heading_track_.clear();
    return;
  }
  const Eigen::Vector3d p_B = fix.p_inW - lever_W(fix, x_.R_BtoW, cfg_.p_AinB);
  const double max_sig = cfg_.heading_init_max_sigma_rad;
  heading_track_.push_back({time::to_sec(fix.stamp_ns), p_B.head<2>(), odom_distance_m_,
                            0.5 * fix.cov.topLeftCorner<2, 2>().trace(), gyro_heading_rad_});
  // A straight-line fit needs a straight track: keep only the fixes since the
  // (gyro) heading turned by less than heading_init_max_sigma_rad.
  while (std::fabs(heading_track_.back().psi - heading_track_.front().psi) > max_sig) heading_track_.pop_front();
  if (heading_track_.size() < 4) return;
  // Weighted least squares, each fix by its reported variance: the track of a
  // receiver whose fixes range from decimetres (LoS) to tens of metres (NLoS
  // ranges de-weighted, nav/nlos_weighting.hpp) is set by its good fixes.
  // With equal variances this is the plain fit.
  const double n = static_cast<double>(heading_track_.size());
  double sw = 0.0, tm = 0.0, sm = 0.0;
  Eigen::Vector2d pm = Eigen::Vector2d::Zero();
  for (const auto& q : heading_track_) {
    const double w = 1.0 / q.var;
    sw += w;
    tm += w * q.t;
    sm += w * q.s;
    pm += w * q.xy;
  }
  if (!(sw > 0.0) || !std::isfinite(sw)) return;
  tm /= sw;
  sm /= sw;
  pm /= sw;
  double stt = 0.0, sts = 0.0;
  Eigen::Vector2d stp = Eigen::Vector2d::Zero();
  for (const auto& q : heading_track_) {
    const double w = 1.0 / q.var;
    stt += w * (q.t - tm) * (q.t - tm);
    sts += w * (q.t - tm) * (q.s - sm);
    stp += w * (q.t - tm) * (q.xy - pm);
  }
  if (stt <= 0.0) return;
  const Eigen::Vector2d vel = stp / stt;
  const double yaw = std::atan2(vel.y(), vel.x());
  // The heading error is the cross-track error of the fitted velocity over
  // the along-track slope. That slope comes from the wheels (the same fit of
  // the odometry distance), not from the fixes' fitted speed, which the noise
  // inflates.
  const double along = std::max(sts / stt, 0.05);
  // Noise level: the reported one, or the fit residuals' when larger (a
  // covariance that claims too little: the whitened residuals' chi^2 per
  // degree of freedom scales it). Residuals correlated in time (a fix held
  // over several epochs, a filtered input) carry fewer independent samples:
  // AR(1) effective sample size, factor (1 - rho) / (1 + rho).
  double ss = 0.0, s1 = 0.0;
  Eigen::Vector2d r_prev = Eigen::Vector2d::Zero();
  bool first = true;
  for (const auto& q : heading_track_) {
    const Eigen::Vector2d r = (q.xy - pm - vel * (q.t - tm)) / std::sqrt(q.var);  // whitened
    ss += r.squaredNorm();
    if (!first) s1 += r.dot(r_prev);
    r_prev = r;
    first = false;
  }
  const double scale = std::max(1.0, ss / (2.0 * (n - 2.0)));
  const double rho = ss > 0.0 ? std::clamp(s1 / ss, 0.0, 0.99) : 0.0;
  const double n_eff_factor = (1.0 - rho) / (1.0 + rho);
  // And the fitted speed must agree with the wheels: its along-track error,
  // beyond the odometry's own sigma, is one direct sample of the velocity
  // error (a fix that is held, or lags, while the robot moves shows up here
  // and not in the residuals).
  const double dv = vel.norm() - along;
  const double sig_vel =
      std::max(std::sqrt(scale / (stt * n_eff_factor)), std::sqrt(std::max(0.0, dv * dv - odom_sigma_ * odom_sigma_)));
  const double sig_noise = sig_vel / along;
  // The regression gives about the mean heading of the track; the heading
  // now differs from it by what the gyro turned since.
  double psi_mean = 0.0;
  for (const auto& q : heading_track_) psi_mean += q.psi / (q.var * sw);
  const double turn = std::fabs(heading_track_.back().psi - psi_mean);
  const double s_fit = std::sqrt(sig_noise * sig_noise + turn * turn);
  if (s_fit > max_sig) return;
  const double s_y = std::max(cfg_.heading_min_sigma_rad, s_fit);
  const Eigen::Vector2d rp = so3::roll_pitch_of(x_.R_BtoW);
  x_.R_BtoW = so3::from_rpy(rp.x(), rp.y(), yaw);
  x_.v_BinW = x_.R_BtoW * Eigen::Vector3d(odom_vx_, 0.0, 0.0);
  // The old yaw and velocity are discarded with their correlations. Roll and
  // pitch are kept, and so are their correlations with the position and the
  // biases: the gravity updates at rest determine g dtheta_xy + db_a far
  // better than either, and zeroing that correlation would make the
  // difference direction (the roll <-> b_a,y ambiguity) overconfident.
  P_.row(kTh + 2).setZero();
  P_.col(kTh + 2).setZero();
  P_(kTh + 2, kTh + 2) = s_y * s_y;
  P_.block<3, 15>(kV, 0).setZero();
  P_.block<15, 3>(0, kV).setZero();
  const double sv = odom_sigma_, snh = cfg_.nonholonomic_sigma_mps;
  P_.block<3, 3>(kV, kV) =
      x_.R_BtoW * Eigen::Vector3d(sv * sv, snh * snh, snh * snh).asDiagonal() * x_.R_BtoW.transpose();
  heading_initialised_ = true;
  heading_track_.clear();
}

void Ekf::process_fix(const PositionFix& fix_in) {
  PositionFix fix = fix_in;
  if (cfg_.two_d_mode) fix.planar = true;
  const int m = fix.planar ? 2 : 3;
  if (const auto why = invalid(fix, fix.planar)) {
    counters_.count(Stream::Fix, *why);
    return;
  }
  if (!fix_order_.admit(fix.stamp_ns)) {
    counters_.count(Stream::Fix, Reason::OutOfOrder);
    return;
  }
  if (!have_imu_) {
    counters_.count(Stream::Fix, Reason::NotInitialised);
    return;
  }
  if (!initialised_) {
    initialise_from_fix(fix);
    counters_.accept(Stream::Fix);
    return;
  }
  const double dt = time::to_sec(fix.stamp_ns - stamp_ns_);
  if (std::fabs(dt) > cfg_.max_fix_extrapolation_s) {
    counters_.count(Stream::Fix, Reason::TooOld);
    return;
  }
  if (!heading_initialised_) try_heading_init(fix);
  // Bias-corrected rate and world acceleration of the latest IMU sample.
  const Eigen::Vector3d w_B = last_imu_.w_B - x_.b_g;
  const Eigen::Vector3d a_W = x_.R_BtoW * (last_imu_.f_B - x_.b_a) + gravity_W();
  const Linearized L = position_model(x_, fix, cfg_.p_AinB, dt, w_B, a_W);
  if (update(L.r, L.H, L.R, Stream::Fix, true, !heading_initialised_)) {
    consecutive_fix_rejects_ = 0;
    rejects_since_accept_ = 0;
    reanchored_ = false;
    rejected_.clear();
    last_accepted_fix_ns_ = std::max(last_accepted_fix_ns_, fix.stamp_ns);
  } else {
    ++consecutive_fix_rejects_;
    ++rejects_since_accept_;
    rejected_.push_back({time::to_sec(fix.stamp_ns), fix.p_inW, fix.cov, m});
    while (rejected_.size() > static_cast<std::size_t>(std::max(cfg_.max_consecutive_fix_rejects, 3)))
      rejected_.pop_front();
    if (consecutive_fix_rejects_ >= cfg_.max_consecutive_fix_rejects && rejected_fixes_agree()) {
      // The fixes agree with each other and not with the filter: the filter
      // is what is wrong. First re-anchor the position (and velocity) on the
      // fixes, keeping the attitude: a burst of biased fixes (multipath, the
      // paper receiver's whole-sample peaks) or a jump for good needs no
      // more. Only when the fixes still disagree after that (a wrong heading,
      // a drift) is the whole state re-initialised from the latest fix, and
      // the heading learnt again from the motion.
      if (!reanchored_) {
        reanchor_on_fix(fix, dt);
        reanchored_ = true;
      } else {
        initialise_from_fix(fix, true);
      }
      counters_.count(Stream::Fix, Reason::ForcedReset);
    }
  }
  if (cfg_.two_d_mode) apply_two_d();
}

void Ekf::apply_two_d() {
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(2, 15);
  H(0, kP + 2) = 1.0;
  H(1, kV + 2) = 1.0;
  Eigen::VectorXd r(2);
  r << cfg_.two_d_z_m - x_.p_BinW.z(), -x_.v_BinW.z();
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(2, 2);
  R(0, 0) = cfg_.two_d_z_sigma_m * cfg_.two_d_z_sigma_m;
  R(1, 1) = cfg_.two_d_vz_sigma_mps * cfg_.two_d_vz_sigma_mps;
  update(r, H, R, Stream::Fix, false, !heading_initialised_);
}

void Ekf::process_odom(const nav::OdomSample& odom) {
  if (const auto why = invalid(odom)) {
    counters_.count(Stream::Odom, *why);
    return;
  }
  if (!odom_order_.admit(odom.stamp_ns)) {
    counters_.count(Stream::Odom, Reason::OutOfOrder);
    return;
  }
  // A velocity is a measurement at its stamp: one from ahead of the filter
  // waits for the IMU prediction to get there (at most kMaxPendingOdom wait).
  if (have_imu_ && odom.stamp_ns > stamp_ns_ && pending_odom_.size() < kMaxPendingOdom) {
    pending_odom_.push_back(odom);
    return;
  }
  apply_odom(odom);
}

void Ekf::apply_pending_odom() {
  while (!pending_odom_.empty() && pending_odom_.front().stamp_ns <= stamp_ns_) {
    apply_odom(pending_odom_.front());
    pending_odom_.pop_front();
  }
}

void Ekf::apply_odom(const nav::OdomSample& odom) {
  if (last_odom_apply_ns_ >= 0 && odom.stamp_ns > last_odom_apply_ns_)
    odom_distance_m_ += 0.5 * (odom_vx_ + odom.v_B.x()) * time::to_sec(odom.stamp_ns - last_odom_apply_ns_);
  last_odom_apply_ns_ = odom.stamp_ns;
  odom_vx_ = odom.v_B.x();
  odom_sigma_ = odom.v_sigma_mps * cfg_.odom_sigma_scale;
  if (!initialised_ || !cfg_.use_odometry) {
    counters_.count(Stream::Odom, Reason::NotInitialised);
    return;
  }
  if (!heading_initialised_) {
    // Without a heading a body velocity says nothing about the world
    // velocity, except when it is zero (a zero-velocity update).
    if (odom.v_B.norm() > 0.02) {
      counters_.count(Stream::Odom, Reason::NotInitialised);
      return;
    }
    const Linearized L = body_velocity_model(x_, odom.v_B, odom_sigma_, false, 0.0);
    update(L.r, L.H, L.R, Stream::Odom);
    return;
  }
  if (last_odom_update_ns_ >= 0 && time::to_sec(odom.stamp_ns - last_odom_update_ns_) < cfg_.odom_period_s - 1e-6)
    return;
  last_odom_update_ns_ = odom.stamp_ns;
  const Linearized L = body_velocity_model(x_, odom.v_B, odom_sigma_, cfg_.nonholonomic, cfg_.nonholonomic_sigma_mps);
  update(L.r, L.H, L.R, Stream::Odom);
}

bool Ekf::update(const Eigen::VectorXd& r, const Eigen::MatrixXd& H, const Eigen::MatrixXd& R, Stream stream, bool gate,
                 bool consider_tilt_and_biases) {
  const Eigen::MatrixXd PHt = P_ * H.transpose();
  const Eigen::MatrixXd S = H * PHt + R;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(S);
  const double d2 = r.dot(ldlt.solve(r));
  const auto m = static_cast<std::size_t>(r.size());
  if (!std::isfinite(d2) || (gate && m <= 6 && d2 > gate_thresh_[m])) {
    counters_.count(stream, Reason::Gated);
    return false;
  }
  Eigen::MatrixXd K = ldlt.solve(PHt.transpose()).transpose();
  if (consider_tilt_and_biases) {
    K.middleRows(kTh, 3).setZero();
    K.middleRows(kBg, 6).setZero();
  }
  const Vec15 dx = K * r;
  const Mat15 IKH = Mat15::Identity() - K * H;
  P_ = IKH * P_ * IKH.transpose() + K * R * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
  x_ = boxplus(x_, dx);
  counters_.accept(stream);
  return true;
}

PoseWithCov Ekf::state() const {
  PoseWithCov out = make_pose(stamp_ns_, x_, P_, last_imu_);
  const EkfHealth h = health();
  out.valid = initialised_ && h != EkfHealth::Diverged;
  out.coasting = h == EkfHealth::Coasting;
  return out;
}

}  // namespace nr5g::nav
