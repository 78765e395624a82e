#include "nr5g/factor_graph/startup_initialiser.hpp"

#include <Eigen/Core>

#include "nr5g/nav/ekf.hpp"
#include "nr5g/nav/multilateration.hpp"

namespace nr5g::factor_graph {

using nav::Mat15;
using nav::Reason;
using nav::Stream;

StartupInitialiser::StartupInitialiser(const SmootherConfig& cfg, Counters& counters)
    : cfg_(cfg), counters_(counters), ekf_([&] {
        nav::EkfConfig e = cfg.init_ekf;
        e.imu = cfg.imu;
        e.p_AinB = cfg.p_AinB;
        return e;
      }()) {}

std::optional<PositionFix> StartupInitialiser::multilaterate(const RangeEpoch& e) const {
  // Start-up only: the kernel's multilateration (plain least squares) on the
  // antenna position (+ clock bias in TDoA) with a weak antenna-height prior
  // (the gNBs are far and low, so the vertical is poorly observed).
  if (e.ranges.size() < static_cast<std::size_t>(e.tdoa ? 4 : 3)) return std::nullopt;
  nav::LeastSquaresConfig ls;
  ls.model = e.tdoa ? nav::RangeModel::Tdoa : nav::RangeModel::Toa;
  ls.z_prior_sigma_m = cfg_.mlat_antenna_z_sigma_m;
  ls.huber_k = 0.0;
  const Eigen::Vector3d p0 = last_mlat_ ? last_mlat_->p_inW : Eigen::Vector3d(0.0, 0.0, cfg_.mlat_antenna_z_m);
  const nav::MlatSolution sol = nav::solve_nlos_weighted(e.ranges, cfg_.nlos_weighting, ls, p0, cfg_.mlat_antenna_z_m);
  if (!sol.ok || !sol.p_UinW.allFinite() || !sol.cov_p_m2.allFinite()) return std::nullopt;
  PositionFix f;
  f.stamp_ns = e.stamp_ns;
  f.p_inW = sol.p_UinW;
  f.cov = sol.cov_p_m2;
  f.point = nav::FixPoint::Antenna;
  return f;
}

std::optional<FirstKeyframe> StartupInitialiser::add_radio(const RadioEpoch& r) {
  // The EKF (pose_fusion's) levels the IMU, initialises the heading from the
  // motion and settles; its state and covariance become the prior.
  std::optional<PositionFix> fix;
  if (r.is_range) {
    fix = multilaterate(r.epoch);
    if (fix) last_mlat_ = fix;
  } else {
    fix = r.fix;
  }
  if (!fix) {
    counters_.count(r.is_range ? Stream::Range : Stream::Fix, Reason::TooFewRanges);
    return std::nullopt;
  }
  ekf_.process_fix(*fix);
  counters_.count(r.is_range ? Stream::Range : Stream::Fix, Reason::NotInitialised);
  if (!ekf_.heading_initialised()) return std::nullopt;
  if (heading_since_ns_ < 0) heading_since_ns_ = r.stamp_ns;
  if (time::to_sec(r.stamp_ns - heading_since_ns_) < cfg_.init_settle_s) return std::nullopt;
  return first_keyframe(r.stamp_ns);
}

FirstKeyframe StartupInitialiser::first_keyframe(time::Ns t) const {
  FirstKeyframe first;
  first.stamp_ns = t;
  // The start-up filter at the epoch's own stamp (the radio may arrive late,
  // after the IMU has moved on): re-run from its checkpoint before it.
  const nav::Ekf at = ekf_.filter_at(t).value_or(ekf_.filter());
  first.x = at.nav();
  first.x.p_BinW -= first.x.v_BinW * time::to_sec(at.stamp_ns() - t);
  const double s2 = cfg_.prior_sigma_scale * cfg_.prior_sigma_scale;
  first.cov = at.covariance() * s2 + Mat15::Identity() * 1e-10;
  return first;
}

}  // namespace nr5g::factor_graph
