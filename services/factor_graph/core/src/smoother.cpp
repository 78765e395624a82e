#include "nr5g/factor_graph/smoother.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

#include <ceres/loss_function.h>
#include <ceres/solver.h>
#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "nr5g/factor_graph/imu_factor.hpp"
#include "nr5g/factor_graph/odom_factor.hpp"
#include "nr5g/factor_graph/position_factor.hpp"
#include "nr5g/factor_graph/preintegration.hpp"
#include "nr5g/factor_graph/range_factor.hpp"
#include "nr5g/nav/chi2.hpp"
#include "nr5g/nav/multilateration.hpp"
#include "nr5g/nav/so3.hpp"

namespace nr5g::factor_graph {

namespace so3 = nav::so3;
using nav::Mat15;
using nav::NavState;
using nav::Reason;
using nav::Stream;

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

struct FixedLagSmoother::Keyframe {
  time::Ns stamp_ns = 0;
  double q[4] = {0, 0, 0, 1};
  double p[3] = {0, 0, 0};
  double v[3] = {0, 0, 0};
  double b[6] = {0, 0, 0, 0, 0, 0};
  double c[1] = {0};
  bool has_clock = false;
  bool coasting = false;
  Mat15 cov = Mat15::Identity();
  /// Factors whose lowest keyframe is this one (unary, the IMU factor to
  /// the next keyframe, the prior): exactly what marginalising it removes.
  std::vector<ceres::ResidualBlockId> ids;
  std::vector<FactorRef> refs;

  std::vector<PriorBlock> blocks() {
    std::vector<PriorBlock> out{{q, true, 4}, {p, false, 3}, {v, false, 3}, {b, false, 6}};
    if (has_clock) out.push_back({c, false, 1});
    return out;
  }
};

FixedLagSmoother::FixedLagSmoother(const SmootherConfig& cfg)
    : cfg_(cfg), ekf_([&] {
        nav::EkfConfig e = cfg.init_ekf;
        e.imu = cfg.imu;
        e.p_AinB = cfg.p_AinB;
        return e;
      }()) {
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  po.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.enable_fast_removal = true;
  problem_ = std::make_unique<ceres::Problem>(po);
  for (int m = 1; m <= 3; ++m)
    rssi_gate_[m] = nav::chi2_quantile(cfg_.rssi_gate_probability, m);
}

FixedLagSmoother::~FixedLagSmoother() = default;

ceres::LossFunction* FixedLagSmoother::make_loss() const {
  switch (cfg_.robust_loss) {
    case RobustLoss::Huber: return new ceres::HuberLoss(cfg_.robust_scale);
    case RobustLoss::Cauchy: return new ceres::CauchyLoss(cfg_.robust_scale);
    case RobustLoss::None: break;
  }
  return nullptr;
}

NavState FixedLagSmoother::nav_of(const Keyframe& kf) const {
  NavState x;
  x.R_BtoW = Eigen::Map<const Eigen::Quaterniond>(kf.q).toRotationMatrix();
  x.p_BinW = Eigen::Map<const Eigen::Vector3d>(kf.p);
  x.v_BinW = Eigen::Map<const Eigen::Vector3d>(kf.v);
  x.b_g = Eigen::Map<const Eigen::Vector3d>(kf.b);
  x.b_a = Eigen::Map<const Eigen::Vector3d>(kf.b + 3);
  return x;
}

// ---------------------------------------------------------------- inputs

void FixedLagSmoother::add_imu(const nav::ImuSample& imu) {
  if (const auto why = nav::invalid(imu)) {
    counters_.count(Stream::Imu, *why);
    return;
  }
  if (last_imu_ns_ >= 0 && imu.stamp_ns <= last_imu_ns_) {
    counters_.count(Stream::Imu, Reason::OutOfOrder);
    return;
  }
  if (last_imu_ns_ >= 0 && time::to_sec(imu.stamp_ns - last_imu_ns_) > cfg_.max_imu_gap_s)
    counters_.count(Stream::Imu, Reason::ImuGap);
  counters_.accept(Stream::Imu);
  last_imu_ns_ = imu.stamp_ns;
  imu_buf_.push_back(imu);
  if (!initialised_) {
    ekf_.process_imu(imu);
    while (imu_buf_.size() > 2000) imu_buf_.pop_front();
  } else if (imu.stamp_ns > out_ns_) {
    const double dt = time::to_sec(imu.stamp_ns - out_ns_);
    nav::propagate(out_x_, &out_P_, out_imu_.f_B, out_imu_.w_B, imu.f_B, imu.w_B, dt,
                           cfg_.imu, dt > cfg_.max_imu_gap_s ? cfg_.gap_noise_scale : 1.0);
    out_ns_ = imu.stamp_ns;
    out_imu_ = imu;
  }
  process_pending();
  // Coasting: no radio has arrived for coast_after_s of IMU time ->
  // keyframes on IMU and odometry alone. Counted from the last radio epoch's
  // arrival, not its stamp: radio that comes late but comes (a busy machine,
  // a 5G link) must find its keyframe slot free, not taken by a coast
  // keyframe stamped after it.
  if (initialised_ && !window_.empty() &&
      time::to_sec(imu.stamp_ns - last_radio_arrival_ns_) > cfg_.coast_after_s &&
      time::to_sec(imu.stamp_ns - window_.back()->stamp_ns) >= cfg_.coast_keyframe_period_s) {
    add_keyframe(imu.stamp_ns, nullptr);
  }
}

void FixedLagSmoother::add_odom(const nav::OdomSample& odom) {
  if (const auto why = nav::invalid(odom)) {
    counters_.count(Stream::Odom, *why);
    return;
  }
  if (!odom_order_.admit(odom.stamp_ns)) {
    counters_.count(Stream::Odom, Reason::OutOfOrder);
    return;
  }
  counters_.accept(Stream::Odom);
  last_odom_ = odom;
  if (!initialised_) ekf_.process_odom(odom);
}

void FixedLagSmoother::add_range_epoch(const RangeEpoch& epoch_in) {
  if (cfg_.coupling != Coupling::Tight) return;
  if (!range_order_.newer(epoch_in.stamp_ns)) {
    counters_.count(Stream::Range, Reason::OutOfOrder);
    return;
  }
  Radio r;
  r.stamp_ns = epoch_in.stamp_ns;
  r.is_range = true;
  r.epoch.stamp_ns = epoch_in.stamp_ns;
  r.epoch.tdoa = epoch_in.tdoa;
  for (const auto& m : epoch_in.ranges) {
    if (const auto why = nav::invalid(m)) {
      counters_.count(Stream::Range, *why);
      continue;
    }
    r.epoch.ranges.push_back(m);
  }
  if (r.epoch.ranges.size() < (r.epoch.tdoa ? 2u : 1u)) {
    counters_.count(Stream::Range, Reason::TooFewRanges);
    return;
  }
  range_order_.admit(epoch_in.stamp_ns);  // only an epoch with enough ranges takes the slot
  pending_.push_back(std::move(r));
  process_pending();
}

void FixedLagSmoother::add_position_fix(const PositionFix& fix) {
  if (cfg_.coupling != Coupling::Loose) return;
  if (const auto why = nav::invalid(fix, fix.planar)) {
    counters_.count(Stream::Fix, *why);
    return;
  }
  if (!fix_order_.admit(fix.stamp_ns)) {
    counters_.count(Stream::Fix, Reason::OutOfOrder);
    return;
  }
  Radio r;
  r.stamp_ns = fix.stamp_ns;
  r.is_range = false;
  r.fix = fix;
  pending_.push_back(std::move(r));
  process_pending();
}

void FixedLagSmoother::add_rssi_pose(const PositionFix& pose) {
  if (const auto why = nav::invalid(pose, pose.planar)) {
    counters_.count(Stream::RssiPose, *why);
    return;
  }
  if (!rssi_order_.admit(pose.stamp_ns)) {
    counters_.count(Stream::RssiPose, Reason::OutOfOrder);
    return;
  }
  rssi_.push_back(pose);
}

// ---------------------------------------------------------------- radio epochs

void FixedLagSmoother::process_pending() {
  // A radio epoch is used once the IMU has reached its stamp (the
  // preintegration up to it must be complete).
  while (!pending_.empty() && last_imu_ns_ >= pending_.front().stamp_ns) {
    const Radio r = std::move(pending_.front());
    pending_.pop_front();
    process_radio(r);
  }
}

std::optional<PositionFix> FixedLagSmoother::multilaterate(const RangeEpoch& e) const {
  // Start-up only: the kernel's multilateration (plain least squares) on the
  // antenna position (+ clock bias in TDoA) with a weak antenna-height prior
  // (the gNBs are far and low, so the vertical is poorly observed).
  if (e.ranges.size() < static_cast<std::size_t>(e.tdoa ? 4 : 3)) return std::nullopt;
  nav::LeastSquaresConfig ls;
  ls.model = e.tdoa ? nav::RangeModel::Tdoa : nav::RangeModel::Toa;
  ls.z_prior_sigma_m = cfg_.mlat_antenna_z_sigma_m;
  ls.huber_k = 0.0;
  const Eigen::Vector3d p0 = last_mlat_ ? last_mlat_->p_inW : Eigen::Vector3d(0.0, 0.0, cfg_.mlat_antenna_z_m);
  const nav::MlatSolution sol = nav::solve_least_squares(e.ranges, ls, p0, cfg_.mlat_antenna_z_m);
  if (!sol.ok || !sol.p_UinW.allFinite() || !sol.cov_p_m2.allFinite()) return std::nullopt;
  PositionFix f;
  f.stamp_ns = e.stamp_ns;
  f.p_inW = sol.p_UinW;
  f.cov = sol.cov_p_m2;
  f.point = nav::FixPoint::Antenna;
  return f;
}

void FixedLagSmoother::process_radio(const Radio& r) {
  last_radio_ns_ = r.stamp_ns;
  last_radio_arrival_ns_ = std::max(r.stamp_ns, last_imu_ns_);
  if (!initialised_) {
    // Start-up: the EKF (pose_fusion) levels the IMU, initialises the heading
    // from the motion and settles; its state and covariance become the prior.
    std::optional<PositionFix> fix;
    if (r.is_range) {
      fix = multilaterate(r.epoch);
      if (fix) last_mlat_ = fix;
    } else {
      fix = r.fix;
    }
    if (!fix) {
      counters_.count(r.is_range ? Stream::Range : Stream::Fix, Reason::TooFewRanges);
      return;
    }
    ekf_.process_fix(*fix);
    counters_.count(r.is_range ? Stream::Range : Stream::Fix, Reason::NotInitialised);
    if (!ekf_.heading_initialised()) return;
    if (heading_since_ns_ < 0) heading_since_ns_ = r.stamp_ns;
    if (time::to_sec(r.stamp_ns - heading_since_ns_) < cfg_.init_settle_s) return;
    start(r);
    return;
  }
  add_keyframe(r.stamp_ns, &r);
}

void FixedLagSmoother::start(const Radio& r) {
  auto kf = std::make_unique<Keyframe>();
  kf->stamp_ns = r.stamp_ns;
  // The start-up filter at the epoch's own stamp (the radio may arrive late,
  // after the IMU has moved on): re-run from its checkpoint before it.
  const nav::Ekf at = ekf_.filter_at(r.stamp_ns).value_or(ekf_.filter());
  NavState x = at.nav();
  x.p_BinW -= x.v_BinW * time::to_sec(at.stamp_ns() - r.stamp_ns);
  {
    Eigen::Map<Eigen::Quaterniond> out_(kf->q);
    out_ = Eigen::Quaterniond(x.R_BtoW).normalized();
  }
  {
    Eigen::Map<Eigen::Vector3d> out_(kf->p);
    out_ = x.p_BinW;
  }
  {
    Eigen::Map<Eigen::Vector3d> out_(kf->v);
    out_ = x.v_BinW;
  }
  {
    Eigen::Map<Eigen::Vector3d> out_(kf->b);
    out_ = x.b_g;
  }
  {
    Eigen::Map<Eigen::Vector3d> out_(kf->b + 3);
    out_ = x.b_a;
  }
  Keyframe& k = *kf;
  window_.push_back(std::move(kf));
  problem_->AddParameterBlock(k.q, 4, &so3_);
  problem_->AddParameterBlock(k.p, 3);
  problem_->AddParameterBlock(k.v, 3);
  problem_->AddParameterBlock(k.b, 6);
  const double s2 = cfg_.prior_sigma_scale * cfg_.prior_sigma_scale;
  const Mat15 P0 = at.covariance() * s2 + Mat15::Identity() * 1e-10;
  std::vector<PriorBlock> pb{{k.q, true, 4}, {k.p, false, 3}, {k.v, false, 3}, {k.b, false, 6}};
  auto prior = prior_from_covariance(pb, P0);
  LinearPrior* raw = prior.release();
  add_factor(k, raw, nullptr, raw->parameter_pointers());
  initialised_ = true;
  attach_radio(k, r);
  attach_rssi(k, &r);
  solve_and_publish(r.stamp_ns);
}

void FixedLagSmoother::add_factor(Keyframe& owner, ceres::CostFunction* cost,
                                  ceres::LossFunction* loss, std::vector<double*> blocks) {
  const ceres::ResidualBlockId id = problem_->AddResidualBlock(cost, loss, blocks);
  owner.ids.push_back(id);
  owner.refs.push_back(FactorRef{cost, loss, std::move(blocks)});
}

void FixedLagSmoother::attach_radio(Keyframe& kf, const Radio& r) {
  if (r.is_range) {
    if (r.epoch.tdoa && !kf.has_clock) {
      kf.has_clock = true;
      // initial clock bias: the mean range excess at the predicted antenna
      const Eigen::Vector3d pA = Eigen::Map<const Eigen::Vector3d>(kf.p) +
                                 Eigen::Map<const Eigen::Quaterniond>(kf.q) * cfg_.p_AinB;
      double s = 0.0;
      for (const auto& m : r.epoch.ranges) s += m.range_m - (pA - m.p_GinW).norm();
      kf.c[0] = s / static_cast<double>(r.epoch.ranges.size());
      problem_->AddParameterBlock(kf.c, 1);
    }
    for (const auto& m : r.epoch.ranges) {
      std::vector<double*> blocks{kf.q, kf.p};
      if (r.epoch.tdoa) blocks.push_back(kf.c);
      add_factor(kf, new RangeFactor(m, cfg_.p_AinB, r.epoch.tdoa), make_loss(), blocks);
    }
    counters_.accept(Stream::Range);
  } else {
    // Paper policy: the RSSI pose replaces the NR5G factor when it is tighter.
    if (cfg_.rssi_policy == RssiPolicy::Swap) {
      for (auto it = rssi_.begin(); it != rssi_.end(); ++it) {
        if (std::fabs(time::to_sec(it->stamp_ns - r.stamp_ns)) > cfg_.rssi_max_dt_s) continue;
        if (it->cov.topLeftCorner<2, 2>().trace() < r.fix.cov.topLeftCorner<2, 2>().trace()) {
          add_factor(kf, PositionResidual::create(*it, cfg_.p_AinB,
                                                  time::to_sec(it->stamp_ns - kf.stamp_ns)),
                     nullptr, {kf.q, kf.p, kf.v});
          counters_.accept(Stream::RssiPose);
          rssi_.erase(it);
          return;
        }
      }
    }
    add_factor(kf, PositionResidual::create(r.fix, cfg_.p_AinB, 0.0), nullptr,
               {kf.q, kf.p, kf.v});
    counters_.accept(Stream::Fix);
  }
}

void FixedLagSmoother::attach_rssi(Keyframe& kf, const Radio* r) {
  while (!rssi_.empty()) {
    const PositionFix& z = rssi_.front();
    const double dt = time::to_sec(z.stamp_ns - kf.stamp_ns);
    if (dt < -cfg_.rssi_max_dt_s) {
      counters_.count(Stream::RssiPose, Reason::TooOld);
      rssi_.pop_front();
      continue;
    }
    if (dt > cfg_.rssi_max_dt_s) return;  // for a later keyframe
    // Swap policy with a fix keyframe: handled (or declined) in attach_radio.
    if (cfg_.rssi_policy == RssiPolicy::Swap && r != nullptr && !r->is_range) {
      rssi_.pop_front();
      continue;
    }
    // Weighted: Mahalanobis gate against the predicted position.
    const int m = z.planar ? 2 : 3;
    const Eigen::Vector3d p_pred = Eigen::Map<const Eigen::Vector3d>(kf.p) +
                                   Eigen::Map<const Eigen::Vector3d>(kf.v) * dt;
    const Eigen::VectorXd e = (z.p_inW - p_pred).head(m);
    const Eigen::MatrixXd S =
        z.cov.topLeftCorner(m, m) + out_P_.block(nav::kP, nav::kP, m, m);
    const double d2 = e.dot(S.ldlt().solve(e));
    if (!(d2 <= rssi_gate_[m])) {
      counters_.count(Stream::RssiPose, Reason::Gated);
    } else {
      add_factor(kf, PositionResidual::create(z, cfg_.p_AinB, dt), nullptr, {kf.q, kf.p, kf.v});
      counters_.accept(Stream::RssiPose);
    }
    rssi_.pop_front();
  }
}

nav::ImuSample FixedLagSmoother::imu_at(time::Ns t) const {
  // Linear interpolation between the buffered samples around t (held at the ends).
  if (imu_buf_.empty()) return nav::ImuSample{t, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  if (t <= imu_buf_.front().stamp_ns) {
    nav::ImuSample s = imu_buf_.front();
    s.stamp_ns = t;
    return s;
  }
  for (std::size_t k = 1; k < imu_buf_.size(); ++k) {
    const nav::ImuSample& b = imu_buf_[k];
    if (b.stamp_ns < t) continue;
    const nav::ImuSample& a = imu_buf_[k - 1];
    const double u = static_cast<double>(t - a.stamp_ns) / static_cast<double>(b.stamp_ns - a.stamp_ns);
    return nav::ImuSample{t, (1.0 - u) * a.f_B + u * b.f_B, (1.0 - u) * a.w_B + u * b.w_B};
  }
  nav::ImuSample s = imu_buf_.back();
  s.stamp_ns = t;
  return s;
}

void FixedLagSmoother::add_keyframe(time::Ns t, const Radio* r) {
  const auto t0 = std::chrono::steady_clock::now();
  Keyframe& ki = *window_.back();
  if (t <= ki.stamp_ns) {
    counters_.count(r != nullptr && !r->is_range ? Stream::Fix : Stream::Range, Reason::OutOfOrder);
    return;
  }
  // Preintegrate [t_i, t_j] from the buffer (interpolated at both ends).
  const NavState xi = nav_of(ki);
  auto pre = std::make_shared<Preintegration>(cfg_.imu, xi.b_g, xi.b_a);
  nav::ImuSample prev = imu_at(ki.stamp_ns);
  for (const nav::ImuSample& s : imu_buf_) {
    if (s.stamp_ns <= ki.stamp_ns) continue;
    if (s.stamp_ns >= t) break;
    const double dt = time::to_sec(s.stamp_ns - prev.stamp_ns);
    pre->integrate(dt, prev.f_B, prev.w_B, s.f_B, s.w_B,
                   dt > cfg_.max_imu_gap_s ? cfg_.gap_noise_scale : 1.0);
    prev = s;
  }
  const nav::ImuSample last = imu_at(t);
  const double dt_last = time::to_sec(t - prev.stamp_ns);
  if (dt_last > 0.0)
    pre->integrate(dt_last, prev.f_B, prev.w_B, last.f_B, last.w_B,
                   dt_last > cfg_.max_imu_gap_s ? cfg_.gap_noise_scale : 1.0);

  auto kf = std::make_unique<Keyframe>();
  kf->stamp_ns = t;
  kf->coasting = r == nullptr;
  const NavState xj = pre->predict(xi);
  {
    Eigen::Map<Eigen::Quaterniond> out_(kf->q);
    out_ = Eigen::Quaterniond(xj.R_BtoW).normalized();
  }
  {
    Eigen::Map<Eigen::Vector3d> out_(kf->p);
    out_ = xj.p_BinW;
  }
  {
    Eigen::Map<Eigen::Vector3d> out_(kf->v);
    out_ = xj.v_BinW;
  }
  std::copy(ki.b, ki.b + 6, kf->b);
  Keyframe& kj = *kf;
  window_.push_back(std::move(kf));
  problem_->AddParameterBlock(kj.q, 4, &so3_);
  problem_->AddParameterBlock(kj.p, 3);
  problem_->AddParameterBlock(kj.v, 3);
  problem_->AddParameterBlock(kj.b, 6);
  add_factor(ki, new ImuFactor(pre), nullptr, {ki.q, ki.p, ki.v, ki.b, kj.q, kj.p, kj.v, kj.b});

  if (cfg_.use_odometry && last_odom_ &&
      std::fabs(time::to_sec(last_odom_->stamp_ns - t)) <= cfg_.odom_max_age_s &&
      (last_odom_factor_ns_ < 0 ||
       time::to_sec(t - last_odom_factor_ns_) >= cfg_.odom_period_s - 1e-6)) {
    last_odom_factor_ns_ = t;
    add_factor(kj,
               OdomResidual::create(last_odom_->v_B, last_odom_->v_sigma_mps * cfg_.odom_sigma_scale,
                                    cfg_.nonholonomic, cfg_.nonholonomic_sigma_mps),
               nullptr, {kj.q, kj.v});
  }
  if (r != nullptr) attach_radio(kj, *r);
  attach_rssi(kj, r);
  while (static_cast<int>(window_.size()) > cfg_.window_size) marginalize_oldest();
  solve_and_publish(t);
  stats_.total_ms = ms_since(t0);
  // Drop IMU samples no longer needed (keep one at or before the newest keyframe).
  while (imu_buf_.size() > 2 && imu_buf_[1].stamp_ns <= t) imu_buf_.pop_front();
}

void FixedLagSmoother::marginalize_oldest() {
  Keyframe& k0 = *window_.front();
  BlockLayout marg, keep;
  for (const PriorBlock& b : k0.blocks()) marg.add(b);
  Keyframe& k1 = *window_[1];
  for (const FactorRef& f : k0.refs)
    for (double* p : f.blocks)
      if (!marg.contains(p)) {
        for (const PriorBlock& b : k1.blocks())
          if (b.ptr == p) keep.add(b);
      }
  auto prior = marginalize(k0.refs, marg, keep);
  for (ceres::ResidualBlockId id : k0.ids) problem_->RemoveResidualBlock(id);
  for (const PriorBlock& b : k0.blocks()) problem_->RemoveParameterBlock(b.ptr);
  KeyframeState hs;
  hs.stamp_ns = k0.stamp_ns;
  hs.x = nav_of(k0);
  hs.clock_bias_m = k0.c[0];
  hs.coasting = k0.coasting;
  hs.cov = k0.cov;
  history_.push_back(hs);
  window_.pop_front();
  LinearPrior* raw = prior.release();
  add_factor(*window_.front(), raw, nullptr, raw->parameter_pointers());
}

void FixedLagSmoother::solve_and_publish(time::Ns t) {
  const auto t0 = std::chrono::steady_clock::now();
  ceres::Solver::Options opt;
  opt.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  opt.max_num_iterations = cfg_.max_iterations;
  opt.num_threads = 1;
  opt.logging_type = ceres::SILENT;
  opt.minimizer_progress_to_stdout = false;
  // The IMU factors are stiff (40 ms of preintegration: mm, 1e-4 rad) and the
  // ranges weak (5 cm at 1 km): LM's default damping (radius 1e4 on the
  // Jacobi-scaled system) would swamp the directions only the ranges see.
  // Warm-started from the preintegrated prediction the problem is nearly
  // linear, so start as Gauss-Newton.
  opt.initial_trust_region_radius = 1e12;
  opt.max_trust_region_radius = 1e16;
  opt.function_tolerance = 1e-8;
  opt.gradient_tolerance = 1e-10;
  opt.parameter_tolerance = 1e-9;
  ceres::Solver::Summary summary;
  ceres::Solve(opt, problem_.get(), &summary);
  stats_.solve_ms = ms_since(t0);
  stats_.iterations = static_cast<int>(summary.iterations.size());
  stats_.window = static_cast<int>(window_.size());
  stats_.initial_cost = summary.initial_cost;
  stats_.final_cost = summary.final_cost;
  stats_.usable = summary.IsSolutionUsable();
  ++stats_.keyframes;

  // Marginal covariance of the newest keyframe: the window is a chain
  // (factors touch one keyframe or two consecutive ones), so eliminating
  // the keyframes oldest first is a block-tridiagonal Schur complement.
  std::vector<BlockLayout> layouts(window_.size());
  BlockLayout all;
  std::vector<int> starts;
  for (std::size_t k = 0; k < window_.size(); ++k) {
    starts.push_back(all.dim());
    for (const PriorBlock& b : window_[k]->blocks()) all.add(b);
  }
  starts.push_back(all.dim());
  std::vector<FactorRef> refs;
  for (const auto& kf : window_) refs.insert(refs.end(), kf->refs.begin(), kf->refs.end());
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  linearize(refs, all, H, g);
  const std::size_t N = window_.size();
  for (std::size_t k = 0; k + 1 < N; ++k) {
    const int a = starts[k], na = starts[k + 1] - a;
    const int b = starts[k + 1], nb = starts[k + 2] - b;
    const Eigen::MatrixXd Hbb_a = H.block(b, a, nb, na);
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(H.block(a, a, na, na));
    H.block(b, b, nb, nb) -= Hbb_a * ldlt.solve(Hbb_a.transpose());
  }
  const int a = starts[N - 1], na = starts[N] - a;
  const Eigen::MatrixXd Hn = H.block(a, a, na, na);
  Eigen::MatrixXd Pn = Hn.ldlt().solve(Eigen::MatrixXd::Identity(na, na));
  Keyframe& kn = *window_.back();
  kn.cov = 0.5 * (Pn.topLeftCorner<15, 15>() + Pn.topLeftCorner<15, 15>().transpose());
  if (!kn.cov.allFinite()) kn.cov = out_P_;
  reset_output(t);
}

void FixedLagSmoother::reset_output(time::Ns t) {
  const Keyframe& kn = *window_.back();
  out_x_ = nav_of(kn);
  out_P_ = kn.cov;
  out_ns_ = t;
  out_imu_ = imu_at(t);
  for (const nav::ImuSample& s : imu_buf_) {
    if (s.stamp_ns <= t) continue;
    const double dt = time::to_sec(s.stamp_ns - out_ns_);
    nav::propagate(out_x_, &out_P_, out_imu_.f_B, out_imu_.w_B, s.f_B, s.w_B, dt,
                           cfg_.imu, dt > cfg_.max_imu_gap_s ? cfg_.gap_noise_scale : 1.0);
    out_ns_ = s.stamp_ns;
    out_imu_ = s;
  }
}

// ---------------------------------------------------------------- outputs

PoseWithCov FixedLagSmoother::latest() const {
  PoseWithCov out;
  if (!initialised_) {
    out = ekf_.state();
    out.valid = false;
    return out;
  }
  out = nav::make_pose(out_ns_, out_x_, out_P_, out_imu_);
  out.valid = true;
  out.coasting = last_radio_ns_ < 0 || time::to_sec(out_ns_ - last_radio_ns_) > cfg_.coast_after_s;
  return out;
}

std::vector<KeyframeState> FixedLagSmoother::history() const {
  std::vector<KeyframeState> out = history_;
  for (const auto& kf : window_) {
    KeyframeState s;
    s.stamp_ns = kf->stamp_ns;
    s.x = nav_of(*kf);
    s.clock_bias_m = kf->c[0];
    s.coasting = kf->coasting;
    s.cov = kf->cov;
    out.push_back(s);
  }
  return out;
}

bool FixedLagSmoother::write_tum(const std::string& path) const {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return false;
  for (const KeyframeState& s : history()) {
    const Eigen::Quaterniond q(s.x.R_BtoW);
    std::fprintf(f, "%.9f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", time::to_sec(s.stamp_ns),
                 s.x.p_BinW.x(), s.x.p_BinW.y(), s.x.p_BinW.z(), q.x(), q.y(), q.z(), q.w());
  }
  return std::fclose(f) == 0;
}

}  // namespace nr5g::factor_graph
