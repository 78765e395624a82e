// factor_graph fixed-lag smoother on synthetic paper-like data: convergence,
// consistency (ANEES), outages, input validation, loose mode, RSSI gating.
#include <cmath>
#include <cstdio>
#include <deque>
#include <random>

#include <gtest/gtest.h>

#include "nr5g/evaluator/pcrb.hpp"
#include "nr5g/factor_graph/smoother.hpp"
#include "nr5g/nav/chi2.hpp"
#include "nr5g/nav/so3.hpp"
#include "synthetic.hpp"

namespace nr5g {
namespace {

using factor_graph::FixedLagSmoother;
using factor_graph::SmootherConfig;
using nav::Reason;
using nav::Stream;

struct Score {
  double rmse_2d = 0.0, max_2d = 0.0;
  double nees_p = 0.0, nees_th = 0.0;
  double anees = 0.0;  ///< NEES of [p, theta] per dof at the 200 Hz output
  std::size_t n = 0;
  std::vector<std::pair<double, double>> err_t;  ///< (t, 2D error)
  bool coasting_seen = false;
};

struct Hooks {
  std::function<void(FixedLagSmoother&, const nav::ImuSample&)> imu;
  std::function<bool(FixedLagSmoother&, nav::RangeEpoch&, const Eigen::Vector3d&)> ranges;
};

Score run_smoother(FixedLagSmoother& fg, const test::SynthOptions& o, double score_after_s, const Hooks& h = {}) {
  Score s;
  double se = 0.0, nees = 0.0;
  std::size_t n_nees = 0;
  sim::TruthSample truth;
  test::SynthSink sink;
  sink.truth = [&](const sim::TruthSample& t) { truth = t; };
  sink.imu = [&](const nav::ImuSample& i) {
    if (h.imu)
      h.imu(fg, i);
    else
      fg.add_imu(i);
    if (!fg.initialised() || truth.stamp_ns != i.stamp_ns) return;
    const auto out = fg.latest();
    if (out.coasting) s.coasting_seen = true;
    if (time::to_sec(i.stamp_ns) < score_after_s || out.stamp_ns != i.stamp_ns) return;
    const Eigen::Vector3d e = out.p_BinW - truth.p_BinW;
    const double e2 = e.head<2>().norm();
    se += e2 * e2;
    s.max_2d = std::max(s.max_2d, e2);
    ++s.n;
    if (s.n % 20 == 0) s.err_t.push_back({time::to_sec(i.stamp_ns), e2});
    if (s.n % 40 == 0) {  // every 0.2 s
      Eigen::Matrix<double, 6, 1> d;
      d.head<3>() = e;
      d.tail<3>() = nav::so3::log_q(out.q_BtoW.conjugate() * truth.q_BtoW);
      nees += d.dot(out.cov_p_theta.ldlt().solve(d)) / 6.0;
      s.nees_p += d.head<3>().dot(out.cov_p_theta.topLeftCorner<3, 3>().ldlt().solve(d.head<3>())) / 3.0;
      s.nees_th += d.tail<3>().dot(out.cov_p_theta.bottomRightCorner<3, 3>().ldlt().solve(d.tail<3>())) / 3.0;
      ++n_nees;
      if (std::getenv("NEES_TRACE") && n_nees % 10 == 0)
        std::printf("t %.1f dth %.4f %.4f %.4f sd %.4f %.4f %.4f\n", time::to_sec(i.stamp_ns), d[3], d[4], d[5],
                    std::sqrt(out.cov_p_theta(3, 3)), std::sqrt(out.cov_p_theta(4, 4)),
                    std::sqrt(out.cov_p_theta(5, 5)));
    }
  };
  sink.odom = [&](const nav::OdomSample& d) { fg.add_odom(d); };
  sink.ranges = [&](const nav::RangeEpoch& e, const Eigen::Vector3d& pA) {
    nav::RangeEpoch ee = e;
    if (h.ranges && !h.ranges(fg, ee, pA)) return;
    fg.add_range_epoch(ee);
  };
  test::run_synthetic(o, sink);
  s.rmse_2d = std::sqrt(se / static_cast<double>(std::max<std::size_t>(s.n, 1)));
  s.anees = nees / static_cast<double>(std::max<std::size_t>(n_nees, 1));
  s.nees_p /= static_cast<double>(std::max<std::size_t>(n_nees, 1));
  s.nees_th /= static_cast<double>(std::max<std::size_t>(n_nees, 1));
  return s;
}

/// Ranges delivered `delay_s` late (after the IMU of that later time), and
/// every other epoch dropped when `drop_half`: a busy machine or link.
Score run_late(double delay_s, bool drop_half, std::size_t* keyframes = nullptr) {
  test::SynthOptions o;
  o.seed = 21;
  o.duration_s = 40.0;
  SmootherConfig cfg;
  FixedLagSmoother fg(cfg);
  std::deque<nav::RangeEpoch> late;
  int k = 0;
  const time::Ns delay = time::from_sec(delay_s);
  Hooks h;
  h.ranges = [&](FixedLagSmoother&, nav::RangeEpoch& e, const Eigen::Vector3d&) {
    if (drop_half && (k++ % 2)) return false;
    late.push_back(e);
    return false;
  };
  h.imu = [&](FixedLagSmoother& f, const nav::ImuSample& i) {
    f.add_imu(i);
    while (!late.empty() && late.front().stamp_ns + delay <= i.stamp_ns) {
      f.add_range_epoch(late.front());
      late.pop_front();
    }
  };
  const Score sc = run_smoother(fg, o, 15.0, h);
  if (keyframes) *keyframes = fg.history().size();
  return sc;
}

// Issue 13: ranges that arrive late (a loaded machine, a 5G link) or only
// half of them. The smoother makes its keyframe at each epoch's own stamp
// once the epoch arrives; its start-up filter takes late fixes at their
// stamp (ReplayEkf). The 200 Hz output is the newest keyframe propagated, so
// late radio costs accuracy in proportion to the delay, never the start-up.
TEST(FixedLagSmoother, LateAndMissingRangesStillLocalize) {
  std::size_t kf0 = 0, kf1 = 0;
  const Score on = run_late(0.0, false, &kf0);
  const Score l03 = run_late(0.3, false);
  const Score l1 = run_late(1.0, false, &kf1);
  const Score half = run_late(0.0, true);
  std::printf(
      "FG late ranges: on time %.4f m (%zu samples, %zu keyframes), 0.3 s late %.4f m (%.2fx), 1 s late "
      "%.4f m (%.2fx, %zu keyframes), half dropped %.4f m (%.2fx)\n",
      on.rmse_2d, on.n, kf0, l03.rmse_2d, l03.rmse_2d / on.rmse_2d, l1.rmse_2d, l1.rmse_2d / on.rmse_2d, kf1,
      half.rmse_2d, half.rmse_2d / on.rmse_2d);
  ASSERT_GT(on.n, 4000u);
  EXPECT_EQ(l1.n, on.n) << "a 200 Hz output over the whole scored span, however late the radio";
  // Every late epoch still gets its keyframe, but for the last second's
  // 24-25, still on their way when the data ends.
  EXPECT_LE(kf1, kf0);
  EXPECT_GE(kf1 + 25, kf0);
  // Measured: 1.39x, 2.38x, 1.37x (on time 0.011 m). Before (plain start-up
  // EKF, coasting counted from the radio's stamp) 0.3 s late never started.
  EXPECT_LT(l03.rmse_2d / on.rmse_2d, 1.6);
  EXPECT_LT(l1.rmse_2d / on.rmse_2d, 2.8);
  EXPECT_LT(half.rmse_2d / on.rmse_2d, 1.6);
}

TEST(FixedLagSmoother, ConvergesOnSyntheticRangesFromFiveGnbs) {
  FixedLagSmoother fg(SmootherConfig{});
  test::SynthOptions o;
  o.duration_s = 60.0;
  const Score s = run_smoother(fg, o, 15.0);
  std::printf("FG tight: 2D RMSE %.4f m, max %.4f m, %zu samples, ANEES %.2f; keyframes %zu; last update %.2f ms; %s\n",
              s.rmse_2d, s.max_2d, s.n, s.anees, fg.history().size(), fg.last_update().total_ms,
              fg.counters().summary().c_str());
  RecordProperty("rmse_2d_m", std::to_string(s.rmse_2d));
  ASSERT_TRUE(fg.initialised());
  EXPECT_GT(s.n, 8000u);
  EXPECT_LT(s.rmse_2d, 0.05);
  EXPECT_GT(fg.history().size(), 1000u);
}

// Consistency of the 200 Hz output over 8 Monte Carlo seeds (200..207). Each run's
// time-averaged NEES/dof counts as one 6-dof chi^2 sample (the errors within a run
// are correlated). Figures and history: docs/estimation.md ("Consistency").
TEST(FixedLagSmoother, AneesInsideChiSquareBandOverMonteCarloRuns) {
  const int runs = 8;
  double sum = 0.0;
  for (int k = 0; k < runs; ++k) {
    FixedLagSmoother fg(SmootherConfig{});
    test::SynthOptions o;
    o.seed = 200 + static_cast<uint64_t>(k);
    o.duration_s = 30.0;
    const Score sc = run_smoother(fg, o, 14.0);
    std::printf("  run %d (seed %d): NEES/dof [p, theta] %.2f, p %.2f, theta %.2f; 2D RMSE %.4f m\n", k, 200 + k,
                sc.anees, sc.nees_p, sc.nees_th, sc.rmse_2d);
    sum += sc.anees;
  }
  const double anees = sum / runs;
  const auto [lo, hi] = nav::anees_band_95(6.0 * runs);
  std::printf("FG ANEES [p, theta] %.3f, 95%% band [%.3f, %.3f]\n", anees, lo, hi);
  RecordProperty("anees", std::to_string(anees));
  EXPECT_GT(anees, lo);
  EXPECT_LT(anees, hi);
}

// Efficiency: over Monte Carlo seeds, the 200 Hz output's 2D RMSE at the base
// against the radio-inertial PCRB of the same data (evaluator's pcrb.hpp: IMU
// and the five gNBs' 5 cm ranges) over the same stamps. Two independent
// pieces of code: the Ceres smoother with its preintegration and
// marginalisation, and the covariance recursion at the truth. Below the band:
// a bound that misses a noise term, or an estimator using information the
// data do not hold; above it: an inefficient estimator. The smoother runs
// without odometry so both have the same information (the start-up EKF still
// uses the odometry at rest). Each seed draws its own IMU biases, so the pooled
// ratio compares like with like. PCRB_RUNS=N changes the seed count;
// PCRB_WITH_ODOMETRY=1 also prints (no assertion) both with the wheel
// odometry. Figures: docs/evaluation.md ("PCRB").
double rmse_over_pcrb(int runs, bool odometry, double range_sigma_m) {
  double sum_mse = 0.0, sum_bound2 = 0.0;
  for (int k = 0; k < runs; ++k) {
    test::SynthOptions o;
    o.seed = 300 + static_cast<uint64_t>(k);
    o.duration_s = 30.0;
    o.range_sigma_m = range_sigma_m;
    SmootherConfig cfg;
    cfg.use_odometry = odometry;
    FixedLagSmoother fg(cfg);
    const double score_after_s = 14.0;
    const Score sc = run_smoother(fg, o, score_after_s);

    eval::PcrbModel model;
    model.sim.seed = o.seed;
    model.p_AinB = o.p_AinB;
    model.use_odometry = odometry;
    const auto gnbs = test::paper_gnbs();
    for (std::size_t g = 0; g < gnbs.size(); ++g) model.gnb[static_cast<uint32_t>(g)] = gnbs[g];
    model.end_ns = time::from_sec(o.duration_s);
    std::vector<eval::RangeBoundEpoch> epochs;
    const time::Ns period = time::from_sec(1.0 / o.radio_rate_hz);
    for (time::Ns t = period; t <= model.end_ns; t += period) {
      eval::RangeBoundEpoch e;
      e.stamp_ns = t;
      for (std::size_t g = 0; g < gnbs.size(); ++g) e.sigma_m.emplace_back(static_cast<uint32_t>(g), o.range_sigma_m);
      epochs.push_back(std::move(e));
    }
    const auto bound =
        eval::pcrb_rms(eval::radio_inertial_pcrb(model, epochs), time::from_sec(score_after_s), model.end_ns);
    std::printf("  seed %d%s: 2D RMSE %.5f m, PCRB %.5f m (%zu samples), ratio %.2f\n", 300 + k,
                odometry ? " (odometry)" : "", sc.rmse_2d, bound.base_rms_m, bound.samples,
                sc.rmse_2d / bound.base_rms_m);
    EXPECT_GT(bound.samples, 3000u);
    sum_mse += sc.rmse_2d * sc.rmse_2d;
    sum_bound2 += bound.base_rms_m * bound.base_rms_m;
  }
  return std::sqrt(sum_mse / sum_bound2);
}

TEST(FixedLagSmoother, RmseIsAtTheRadioInertialPcrbOverMonteCarloRuns) {
  const int runs = std::getenv("PCRB_RUNS") ? std::max(1, std::atoi(std::getenv("PCRB_RUNS"))) : 8;
  // 2 mm ranges (paper-like precision): the base error is then mostly the
  // tilt under the 1 m lever arm, the part that depends on how well the
  // estimator separates tilt from accelerometer bias. Seeds scatter 0.8-1.6
  // (one tilt draw each); halving the bound's IMU noise moves the pooled ratio
  // from 1.10 to 1.58, out of the band.
  const double ratio = rmse_over_pcrb(runs, false, 0.002);
  std::printf("FG RMSE / PCRB (IMU + ranges) over %d seeds: %.3f\n", runs, ratio);
  RecordProperty("rmse_over_pcrb", std::to_string(ratio));
  EXPECT_GT(ratio, 0.8);
  EXPECT_LT(ratio, 1.4);
  if (std::getenv("PCRB_WITH_ODOMETRY")) {
    std::printf("FG RMSE / PCRB (IMU + ranges + odometry) over %d seeds: %.3f\n", runs,
                rmse_over_pcrb(runs, true, 0.002));
    std::printf("FG RMSE / PCRB at 5 cm ranges, without / with odometry: %.3f / %.3f\n",
                rmse_over_pcrb(runs, false, 0.05), rmse_over_pcrb(runs, true, 0.05));
  }
}

TEST(FixedLagSmoother, CoastsThroughA30sOutageAndRecoversWithin2s) {
  FixedLagSmoother fg(SmootherConfig{});
  test::SynthOptions o;
  o.duration_s = 75.0;
  o.outage_start_s = 30.0;
  o.outage_length_s = 30.0;
  const Score s = run_smoother(fg, o, 15.0);
  double worst_outage = 0.0, worst_after = 0.0;
  for (const auto& [t, e] : s.err_t) {
    if (t >= 30.0 && t < 60.0) worst_outage = std::max(worst_outage, e);
    if (t >= 62.0) worst_after = std::max(worst_after, e);
  }
  std::printf("FG outage: worst 2D error during 30 s outage %.3f m, after recovery (+2 s) %.3f m\n", worst_outage,
              worst_after);
  EXPECT_TRUE(s.coasting_seen);
  EXPECT_LT(worst_outage, 5.0);
  EXPECT_LT(worst_after, 0.15);
}

TEST(FixedLagSmoother, CountsNaNOutOfOrderAndGapsWithoutCrashing) {
  FixedLagSmoother fg(SmootherConfig{});
  test::SynthOptions o;
  o.duration_s = 30.0;
  Hooks h;
  int k = 0;
  h.imu = [&](FixedLagSmoother& f, const nav::ImuSample& i) {
    ++k;
    if (k % 997 == 0) {
      nav::ImuSample bad = i;
      bad.w_B.y() = std::numeric_limits<double>::quiet_NaN();
      f.add_imu(bad);
      return;
    }
    const double t = time::to_sec(i.stamp_ns);
    if (t > 20.0 && t < 21.5) return;  // a 1.5 s IMU gap
    f.add_imu(i);
    if (k % 501 == 0) f.add_imu(i);  // duplicate stamp
  };
  int e = 0;
  h.ranges = [&](FixedLagSmoother& f, nav::RangeEpoch& ep, const Eigen::Vector3d&) {
    ++e;
    if (e % 50 == 0) ep.ranges[1].range_m = std::numeric_limits<double>::quiet_NaN();
    if (e % 77 == 0) {
      nav::RangeEpoch old = ep;
      old.stamp_ns -= 200'000'000;
      f.add_range_epoch(old);  // out of order once the current one is in
    }
    return true;
  };
  const Score s = run_smoother(fg, o, 24.0, h);
  const auto& c = fg.counters();
  std::printf("FG robustness: %s; 2D RMSE after the gap %.3f m\n", c.summary().c_str(), s.rmse_2d);
  EXPECT_GT(c.get(Stream::Imu, Reason::NonFinite), 0u);
  EXPECT_GT(c.get(Stream::Imu, Reason::OutOfOrder), 0u);
  EXPECT_EQ(c.get(Stream::Imu, Reason::ImuGap), 1u);
  EXPECT_GT(c.get(Stream::Range, Reason::NonFinite), 0u);
  EXPECT_GT(c.get(Stream::Range, Reason::OutOfOrder), 0u);
  EXPECT_TRUE(fg.latest().p_BinW.allFinite());
  EXPECT_LT(s.rmse_2d, 0.1);
}

TEST(FixedLagSmoother, LooseModeFusesPositionFixes) {
  SmootherConfig cfg;
  cfg.coupling = factor_graph::Coupling::Loose;
  FixedLagSmoother fg(cfg);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n01(0.0, 1.0);
  test::SynthOptions o;
  o.duration_s = 40.0;
  Hooks h;
  h.ranges = [&](FixedLagSmoother& f, nav::RangeEpoch& ep, const Eigen::Vector3d& pA) {
    f.add_position_fix(test::noisy_fix(ep.stamp_ns, pA, rng, n01));
    return false;
  };
  const Score s = run_smoother(fg, o, 15.0, h);
  std::printf("FG loose: 2D RMSE %.4f m (fixes 0.071 m 2D)\n", s.rmse_2d);
  EXPECT_TRUE(fg.initialised());
  EXPECT_LT(s.rmse_2d, 0.06);
}

TEST(FixedLagSmoother, WeightedRssiPoseGatesAnOutlier) {
  FixedLagSmoother fg(SmootherConfig{});
  test::SynthOptions o;
  o.duration_s = 25.0;
  Hooks h;
  int e = 0;
  h.ranges = [&](FixedLagSmoother& f, nav::RangeEpoch& ep, const Eigen::Vector3d& pA) {
    if (++e % 25 == 0 && f.initialised()) {
      nav::PositionFix rssi;
      rssi.stamp_ns = ep.stamp_ns;
      rssi.point = nav::FixPoint::Base;
      rssi.planar = true;
      rssi.p_inW = pA - Eigen::Vector3d(0, 0, 1) + Eigen::Vector3d(e % 50 == 0 ? 8.0 : 0.0, 0, 0);
      rssi.cov = Eigen::Matrix3d::Identity() * 0.25;
      f.add_rssi_pose(rssi);
    }
    return true;
  };
  const Score s = run_smoother(fg, o, 15.0, h);
  EXPECT_GT(fg.counters().get(Stream::RssiPose, Reason::Gated), 0u);
  EXPECT_GT(fg.counters().accepted_of(Stream::RssiPose), 0u);
  EXPECT_LT(s.rmse_2d, 0.05);
}

TEST(FixedLagSmoother, WritesTheSmoothedTrajectory) {
  FixedLagSmoother fg(SmootherConfig{});
  test::SynthOptions o;
  o.duration_s = 16.0;
  run_smoother(fg, o, 100.0);
  const std::string path = ::testing::TempDir() + "/fg_traj.tum";
  ASSERT_TRUE(fg.write_tum(path));
  std::FILE* f = std::fopen(path.c_str(), "r");
  ASSERT_NE(f, nullptr);
  int lines = 0;
  for (int ch; (ch = std::fgetc(f)) != EOF;) lines += ch == '\n';
  std::fclose(f);
  EXPECT_EQ(static_cast<std::size_t>(lines), fg.history().size());
  EXPECT_GT(lines, 10);
}

TEST(SmootherConfig, ParsesProfilesAndRefusesBadNoise) {
  const auto ok =
      config::Node::from_string("factor_graph:\n  coupling: loose\n  rssi_policy: swap\n  window_size: 12\n", "t.yaml");
  const SmootherConfig c = factor_graph::parse_smoother_config(ok);
  EXPECT_EQ(c.coupling, factor_graph::Coupling::Loose);
  EXPECT_EQ(c.rssi_policy, factor_graph::RssiPolicy::Swap);
  EXPECT_EQ(c.window_size, 12);
  const auto bad = config::Node::from_string("factor_graph:\n  gyroscope_noise_density: -1\n", "t.yaml");
  try {
    factor_graph::parse_smoother_config(bad);
    FAIL();
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("gyroscope_noise_density"), std::string::npos);
  }
}

}  // namespace
}  // namespace nr5g
