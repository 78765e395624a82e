#include "nr5g/factor_graph/keyframe_window.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include <ceres/loss_function.h>
#include <ceres/solver.h>
#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "nr5g/factor_graph/imu_factor.hpp"
#include "nr5g/factor_graph/marginalizer.hpp"
#include "nr5g/factor_graph/odom_factor.hpp"
#include "nr5g/factor_graph/position_factor.hpp"
#include "nr5g/factor_graph/preintegration.hpp"
#include "nr5g/factor_graph/range_factor.hpp"
#include "nr5g/nav/chi2.hpp"

namespace nr5g::factor_graph {

using nav::Mat15;
using nav::NavState;
using nav::Reason;
using nav::Stream;

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

struct KeyframeWindow::Keyframe {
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
  /// Sets the pose and velocity (the biases are set by the caller).
  void set(const NavState& x) {
    Eigen::Map<Eigen::Quaterniond> q_out(q);
    Eigen::Map<Eigen::Vector3d> p_out(p), v_out(v);
    q_out = Eigen::Quaterniond(x.R_BtoW).normalized();
    p_out = x.p_BinW;
    v_out = x.v_BinW;
  }
  NavState nav() const {
    NavState x;
    x.R_BtoW = Eigen::Map<const Eigen::Quaterniond>(q).toRotationMatrix();
    x.p_BinW = Eigen::Map<const Eigen::Vector3d>(p);
    x.v_BinW = Eigen::Map<const Eigen::Vector3d>(v);
    x.b_g = Eigen::Map<const Eigen::Vector3d>(b);
    x.b_a = Eigen::Map<const Eigen::Vector3d>(b + 3);
    return x;
  }
  KeyframeState state() const {
    KeyframeState s;
    s.stamp_ns = stamp_ns;
    s.x = nav();
    s.clock_bias_m = c[0];
    s.coasting = coasting;
    s.cov = cov;
    return s;
  }
};

KeyframeWindow::KeyframeWindow(const SmootherConfig& cfg, Counters& counters) : cfg_(cfg), counters_(counters) {
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  po.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.enable_fast_removal = true;
  problem_ = std::make_unique<ceres::Problem>(po);
  for (int m = 1; m <= 3; ++m) rssi_gate_[m] = nav::chi2_quantile(cfg_.rssi_gate_probability, m);
}

KeyframeWindow::~KeyframeWindow() = default;

ceres::LossFunction* KeyframeWindow::make_loss() const {
  switch (cfg_.robust_loss) {
    case RobustLoss::Huber:
      return new ceres::HuberLoss(cfg_.robust_scale);
    case RobustLoss::Cauchy:
      return new ceres::CauchyLoss(cfg_.robust_scale);
    case RobustLoss::None:
      break;
  }
  return nullptr;
}

void KeyframeWindow::add_blocks(Keyframe& k) {
  problem_->AddParameterBlock(k.q, 4, &so3_);
  problem_->AddParameterBlock(k.p, 3);
  problem_->AddParameterBlock(k.v, 3);
  problem_->AddParameterBlock(k.b, 6);
}

void KeyframeWindow::add_factor(Keyframe& owner, ceres::CostFunction* cost, ceres::LossFunction* loss,
                                std::vector<double*> blocks) {
  const ceres::ResidualBlockId id = problem_->AddResidualBlock(cost, loss, blocks);
  owner.ids.push_back(id);
  owner.refs.push_back(FactorRef{cost, loss, std::move(blocks)});
}

// ---------------------------------------------------------------- keyframes

void KeyframeWindow::start(const FirstKeyframe& first, const RadioEpoch& r, const Mat15& P_out) {
  auto kf = std::make_unique<Keyframe>();
  kf->stamp_ns = first.stamp_ns;
  kf->set(first.x);
  Eigen::Map<Eigen::Vector3d> bg_out(kf->b), ba_out(kf->b + 3);
  bg_out = first.x.b_g;
  ba_out = first.x.b_a;
  Keyframe& k = *kf;
  window_.push_back(std::move(kf));
  add_blocks(k);
  std::vector<PriorBlock> pb{{k.q, true, 4}, {k.p, false, 3}, {k.v, false, 3}, {k.b, false, 6}};
  auto prior = prior_from_covariance(pb, first.cov);
  LinearPrior* raw = prior.release();
  add_factor(k, raw, nullptr, raw->parameter_pointers());
  attach_radio(k, r);
  attach_rssi(k, &r, P_out);
}

std::shared_ptr<Preintegration> KeyframeWindow::preintegrate(const Keyframe& ki, time::Ns t,
                                                             const ImuBuffer& imu) const {
  // [t_i, t_j] from the buffer, interpolated at both ends.
  const NavState xi = ki.nav();
  auto pre = std::make_shared<Preintegration>(cfg_.imu, xi.b_g, xi.b_a);
  nav::ImuSample prev = imu.at(ki.stamp_ns);
  for (const nav::ImuSample& s : imu) {
    if (s.stamp_ns <= ki.stamp_ns) continue;
    if (s.stamp_ns >= t) break;
    const double dt = time::to_sec(s.stamp_ns - prev.stamp_ns);
    pre->integrate(dt, prev.f_B, prev.w_B, s.f_B, s.w_B, dt > cfg_.max_imu_gap_s ? cfg_.gap_noise_scale : 1.0);
    prev = s;
  }
  const nav::ImuSample last = imu.at(t);
  const double dt_last = time::to_sec(t - prev.stamp_ns);
  if (dt_last > 0.0)
    pre->integrate(dt_last, prev.f_B, prev.w_B, last.f_B, last.w_B,
                   dt_last > cfg_.max_imu_gap_s ? cfg_.gap_noise_scale : 1.0);
  return pre;
}

bool KeyframeWindow::add_keyframe(time::Ns t, const RadioEpoch* r, const ImuBuffer& imu, const Mat15& P_out) {
  Keyframe& ki = *window_.back();
  if (t <= ki.stamp_ns) {
    counters_.count(r != nullptr && !r->is_range ? Stream::Fix : Stream::Range, Reason::OutOfOrder);
    return false;
  }
  const std::shared_ptr<Preintegration> pre = preintegrate(ki, t, imu);
  auto kf = std::make_unique<Keyframe>();
  kf->stamp_ns = t;
  kf->coasting = r == nullptr;
  kf->set(pre->predict(ki.nav()));
  std::copy(ki.b, ki.b + 6, kf->b);
  Keyframe& kj = *kf;
  window_.push_back(std::move(kf));
  add_blocks(kj);
  add_factor(ki, new ImuFactor(pre), nullptr, {ki.q, ki.p, ki.v, ki.b, kj.q, kj.p, kj.v, kj.b});
  attach_odom(kj, t);
  if (r != nullptr) attach_radio(kj, *r);
  attach_rssi(kj, r, P_out);
  return true;
}

// ---------------------------------------------------------------- factors

void KeyframeWindow::attach_odom(Keyframe& kj, time::Ns t) {
  if (cfg_.use_odometry && last_odom_ && std::fabs(time::to_sec(last_odom_->stamp_ns - t)) <= cfg_.odom_max_age_s &&
      (last_odom_factor_ns_ < 0 || time::to_sec(t - last_odom_factor_ns_) >= cfg_.odom_period_s - 1e-6)) {
    last_odom_factor_ns_ = t;
    add_factor(kj,
               OdomResidual::create(last_odom_->v_B, last_odom_->v_sigma_mps * cfg_.odom_sigma_scale, cfg_.nonholonomic,
                                    cfg_.nonholonomic_sigma_mps),
               nullptr, {kj.q, kj.v});
  }
}

void KeyframeWindow::attach_radio(Keyframe& kf, const RadioEpoch& r) {
  if (r.is_range) {
    if (r.epoch.tdoa && !kf.has_clock) {
      kf.has_clock = true;
      // initial clock bias: the mean range excess at the predicted antenna
      const Eigen::Vector3d pA =
          Eigen::Map<const Eigen::Vector3d>(kf.p) + Eigen::Map<const Eigen::Quaterniond>(kf.q) * cfg_.p_AinB;
      double s = 0.0;
      for (const auto& m : r.epoch.ranges) s += m.range_m - (pA - m.p_GinW).norm();
      kf.c[0] = s / static_cast<double>(r.epoch.ranges.size());
      problem_->AddParameterBlock(kf.c, 1);
    }
    for (const auto& m : r.epoch.ranges) {
      std::vector<double*> blocks{kf.q, kf.p};
      if (r.epoch.tdoa) blocks.push_back(kf.c);
      const NlosMixtureConfig& mix = cfg_.nlos_mixture;
      if (mix.enabled && std::isfinite(m.nlos_score))  // the mixture is the robust treatment: no loss on top
        add_factor(kf,
                   new NlosMixtureRangeFactor(m, cfg_.p_AinB, r.epoch.tdoa, m.nlos_score, mix.excess_mean_m,
                                              mix.excess_sigma_m),
                   nullptr, blocks);
      else
        add_factor(kf, new RangeFactor(nav::nlos_weighted(m, cfg_.nlos_weighting), cfg_.p_AinB, r.epoch.tdoa),
                   make_loss(), blocks);
    }
    counters_.accept(Stream::Range);
  } else {
    // Paper policy: the RSSI pose replaces the NR5G factor when it is tighter.
    if (cfg_.rssi_policy == RssiPolicy::Swap) {
      for (auto it = rssi_.begin(); it != rssi_.end(); ++it) {
        if (std::fabs(time::to_sec(it->stamp_ns - r.stamp_ns)) > cfg_.rssi_max_dt_s) continue;
        if (it->cov.topLeftCorner<2, 2>().trace() < r.fix.cov.topLeftCorner<2, 2>().trace()) {
          add_factor(kf, PositionResidual::create(*it, cfg_.p_AinB, time::to_sec(it->stamp_ns - kf.stamp_ns)), nullptr,
                     {kf.q, kf.p, kf.v});
          counters_.accept(Stream::RssiPose);
          rssi_.erase(it);
          return;
        }
      }
    }
    add_factor(kf, PositionResidual::create(r.fix, cfg_.p_AinB, 0.0), nullptr, {kf.q, kf.p, kf.v});
    counters_.accept(Stream::Fix);
  }
}

void KeyframeWindow::attach_rssi(Keyframe& kf, const RadioEpoch* r, const Mat15& P_out) {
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
    // Weighted: Mahalanobis gate against the predicted position (the
    // output's covariance: the newest keyframe's, propagated to now).
    const int m = z.planar ? 2 : 3;
    const Eigen::Vector3d p_pred =
        Eigen::Map<const Eigen::Vector3d>(kf.p) + Eigen::Map<const Eigen::Vector3d>(kf.v) * dt;
    const Eigen::VectorXd e = (z.p_inW - p_pred).head(m);
    const Eigen::MatrixXd S = z.cov.topLeftCorner(m, m) + P_out.block(nav::kP, nav::kP, m, m);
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

// ---------------------------------------------------------------- marginalisation, solve

KeyframeState KeyframeWindow::marginalize_oldest() {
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
  const KeyframeState hs = k0.state();
  window_.pop_front();
  LinearPrior* raw = prior.release();
  add_factor(*window_.front(), raw, nullptr, raw->parameter_pointers());
  return hs;
}

void KeyframeWindow::solve(const Mat15& P_fallback, UpdateStats& stats) {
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
  stats.solve_ms = ms_since(t0);
  stats.iterations = static_cast<int>(summary.iterations.size());
  stats.window = static_cast<int>(window_.size());
  stats.initial_cost = summary.initial_cost;
  stats.final_cost = summary.final_cost;
  stats.usable = summary.IsSolutionUsable();
  ++stats.keyframes;

  Keyframe& kn = *window_.back();
  kn.cov = newest_covariance();
  if (!kn.cov.allFinite()) kn.cov = P_fallback;
}

Mat15 KeyframeWindow::newest_covariance() {
  // Marginal covariance of the newest keyframe: the window is a chain
  // (factors touch one keyframe or two consecutive ones), so eliminating
  // the keyframes oldest first is a block-tridiagonal Schur complement.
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
  return 0.5 * (Pn.topLeftCorner<15, 15>() + Pn.topLeftCorner<15, 15>().transpose());
}

// ---------------------------------------------------------------- states

time::Ns KeyframeWindow::newest_stamp() const { return window_.back()->stamp_ns; }

KeyframeState KeyframeWindow::newest() const { return window_.back()->state(); }

std::vector<KeyframeState> KeyframeWindow::states() const {
  std::vector<KeyframeState> out;
  for (const auto& kf : window_) out.push_back(kf->state());
  return out;
}

}  // namespace nr5g::factor_graph
