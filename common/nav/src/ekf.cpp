#include "nr5g/nav/ekf.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "nr5g/nav/chi2.hpp"
#include "nr5g/nav/measurement_models.hpp"
#include "nr5g/nav/so3.hpp"

namespace nr5g::nav {
namespace {

constexpr std::size_t kMaxPendingOdom = 50;  // 1 s of 50 Hz odometry
/// The heading fit's longest track (s): a bound on its memory and cost with
/// a well-known gyro bias (its own drift bound is usually shorter).
constexpr double kMaxHeadingTrackS = 120.0;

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
  // relative heading: the dead-reckoned track of the heading initialisation
  gyro_heading_rad_ += (0.5 * (last_imu_.w_B + imu.w_B) - x_.b_g).z() * dt;
  last_imu_ = imu;
  stamp_ns_ = imu.stamp_ns;
  apply_pending_odom();

  // The wheels say still (no speed, no turn): the gyro then measures its own
  // bias. Its samples are averaged until the next at-rest update.
  const bool wheels_still =
      std::fabs(odom_vx_) < cfg_.gravity_max_speed_mps && std::fabs(odom_wz_) < cfg_.zero_rate_max_odom_rate_radps;
  if (wheels_still && (imu.w_B - x_.b_g).norm() < cfg_.gravity_max_rate_radps) {
    rest_w_sum_ += imu.w_B * dt;
    rest_w_time_s_ += dt;
  } else {
    rest_w_sum_.setZero();
    rest_w_time_s_ = 0.0;
  }
  if (cfg_.use_gravity &&
      (last_gravity_ns_ < 0 || time::to_sec(imu.stamp_ns - last_gravity_ns_) >= cfg_.gravity_period_s)) {
    last_gravity_ns_ = imu.stamp_ns;
    const Eigen::Vector3d f = imu.f_B - x_.b_a;
    if (std::fabs(f.norm() - gravity_W().norm()) < cfg_.gravity_max_deviation_mps2 &&
        (imu.w_B - x_.b_g).norm() < cfg_.gravity_max_rate_radps && std::fabs(odom_vx_) < cfg_.gravity_max_speed_mps) {
      const Linearized G = gravity_model(x_, imu.f_B, cfg_.gravity_sigma_mps2);
      if (cfg_.use_zero_rate && wheels_still && rest_w_time_s_ >= 0.5 * cfg_.gravity_period_s) {
        // At rest: gravity and the zero angular rate in one update (one at-rest
        // update, counted as gravity). The rate is the gyro's mean over the
        // still time T: white noise density^2 / T.
        const Linearized Z = zero_rate_model(x_, rest_w_sum_ / rest_w_time_s_,
                                             cfg_.imu.gyroscope_noise_density / std::sqrt(rest_w_time_s_));
        Eigen::VectorXd r(6);
        r << G.r, Z.r;
        Eigen::MatrixXd H(6, 15);
        H << G.H, Z.H;
        Eigen::MatrixXd R = Eigen::MatrixXd::Zero(6, 6);
        R.topLeftCorner(3, 3) = G.R;
        R.bottomRightCorner(3, 3) = Z.R;
        update(r, H, R, Stream::Gravity);
        rest_w_sum_.setZero();
        rest_w_time_s_ = 0.0;
      } else {
        update(G.r, G.H, G.R, Stream::Gravity);
      }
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
      return initialised_ ? "heading not yet initialised (waiting for the track to pin it)" : "no fix yet";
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
  // Heading from the dead-reckoned track: the wheels' distance along the
  // gyro heading gives the track's shape, dr_k, up to the start point p0 and
  // the unknown yaw theta of the gyro heading's origin; the fixes give
  // p_k = p0 + R(theta) dr_k + noise. Linear in (p0, a, b) with
  // R = [a -b; b a]: weighted least squares, the heading now is
  // gyro heading + atan2(b, a), taken once its sigma is below
  // heading_init_max_sigma_rad (docs/estimation.md, "Heading initialisation").
  // A straight track is the special case; a turning one keeps every fix.
  const double max_sig = cfg_.heading_init_max_sigma_rad;
  const double t_now = time::to_sec(fix.stamp_ns);
  // The track's span is bounded by the gyro's z bias: its uncertainty turns
  // the dead-reckoned shape by sigma_bg * T over a span T; keep that below a
  // third of the target, and at most kMaxHeadingTrackS.
  const double sig_bgz = std::sqrt(std::max(P_(kBg + 2, kBg + 2), 1e-16));
  const double span = std::min(kMaxHeadingTrackS, max_sig / (3.0 * sig_bgz));
  while (!heading_track_.empty() && t_now - heading_track_.front().t > span) heading_track_.pop_front();
  if (std::fabs(odom_vx_) < cfg_.heading_min_speed_mps) return;  // fixes at rest add no shape
  // The point the fix is of, dead-reckoned: the base's track, plus the lever
  // arm turned by the gyro heading for an antenna fix (the same unknown yaw
  // turns both; a level robot).
  Eigen::Vector2d d = dr_xy_;
  if (fix.point == FixPoint::Antenna) d += Eigen::Rotation2Dd(gyro_heading_rad_) * cfg_.p_AinB.head<2>();
  heading_track_.push_back({t_now, fix.p_inW.head<2>(), d, 0.5 * fix.cov.topLeftCorner<2, 2>().trace()});
  if (heading_track_.size() < 6) return;
  // Each fix weighted by its reported variance: a receiver whose fixes range
  // from decimetres (LoS) to tens of metres (NLoS ranges de-weighted,
  // nav/nlos_weighting.hpp) has its track set by its good fixes.
  using Mat4 = Eigen::Matrix4d;
  using Vec4 = Eigen::Vector4d;
  Mat4 N = Mat4::Zero();
  Vec4 y = Vec4::Zero();
  const auto design = [](const Eigen::Vector2d& dr) {
    Eigen::Matrix<double, 2, 4> A;
    A << 1.0, 0.0, dr.x(), -dr.y(), 0.0, 1.0, dr.y(), dr.x();
    return A;
  };
  double sw = 0.0;
  for (const auto& q : heading_track_) {
    const double w = 1.0 / q.var;
    const Eigen::Matrix<double, 2, 4> A = design(q.dr);
    N += w * A.transpose() * A;
    y += w * A.transpose() * q.xy;
    sw += w;
  }
  if (!(sw > 0.0) || !std::isfinite(sw)) return;
  const Eigen::LDLT<Mat4> ldlt(N);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive() || ldlt.rcond() < 1e-12) return;
  const Vec4 u = ldlt.solve(y);
  const Eigen::Vector2d ab = u.tail<2>();
  const double scale = ab.norm();
  // |(a, b)| is the wheels' scale as the fixes see it: far from 1 the track
  // is not what the fixes followed (held fixes, slip, a wrong association).
  if (!std::isfinite(scale) || scale < 0.5 || scale > 2.0) return;
  const double theta = std::atan2(ab.y(), ab.x());
  // Noise level: the reported one, or the fit residuals' when larger (a
  // covariance that claims too little: the whitened residuals' chi^2 per
  // degree of freedom scales it). Residuals correlated in time (a fix held
  // over several epochs, a filtered input, an NLoS bias that persists) carry
  // fewer independent samples: AR(1) effective sample size, (1 - rho) / (1 + rho).
  const double n = static_cast<double>(heading_track_.size());
  double ss = 0.0, s1 = 0.0, t_mean = 0.0;
  Eigen::Vector2d r_prev = Eigen::Vector2d::Zero();
  bool first = true;
  for (const auto& q : heading_track_) {
    const Eigen::Vector2d r = (q.xy - design(q.dr) * u) / std::sqrt(q.var);  // whitened
    ss += r.squaredNorm();
    if (!first) s1 += r.dot(r_prev);
    r_prev = r;
    first = false;
    t_mean += q.t / (q.var * sw);
  }
  const double chi2_scale = std::max(1.0, ss / (2.0 * n - 4.0));
  const double rho = ss > 0.0 ? std::clamp(s1 / ss, 0.0, 0.99) : 0.0;
  const double n_eff_factor = (1.0 - rho) / (1.0 + rho);
  const Mat4 C = ldlt.solve(Mat4::Identity()) * (chi2_scale / n_eff_factor);
  const Eigen::Vector2d perp(-ab.y() / scale, ab.x() / scale);
  const double sig_noise = std::sqrt(std::max(0.0, perp.dot(C.bottomRightCorner<2, 2>() * perp))) / scale;
  // theta is about the gyro heading's offset at the track's (weighted) mean
  // time; the heading now carries the gyro z bias's drift since then.
  const double drift = sig_bgz * (t_now - t_mean);
  const double s_fit = std::sqrt(sig_noise * sig_noise + drift * drift);
  if (s_fit > max_sig) return;
  const double yaw = gyro_heading_rad_ + theta;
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
    dr_xy_ += 0.5 * (odom_vx_ + odom.v_B.x()) * time::to_sec(odom.stamp_ns - last_odom_apply_ns_) *
              Eigen::Vector2d(std::cos(gyro_heading_rad_), std::sin(gyro_heading_rad_));
  last_odom_apply_ns_ = odom.stamp_ns;
  odom_vx_ = odom.v_B.x();
  odom_wz_ = odom.w_B.z();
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
