// pose_fusion EKF: update Jacobians, convergence, gating, NEES, input validation.
#include <cmath>
#include <deque>
#include <functional>
#include <random>

#include <gtest/gtest.h>

#include "nr5g/nav/chi2.hpp"
#include "nr5g/nav/ekf.hpp"
#include "nr5g/nav/measurement_models.hpp"
#include "nr5g/nav/so3.hpp"
#include "synthetic.hpp"

namespace nr5g {
namespace {

using namespace nav;

NavState some_state() {
  NavState x;
  x.R_BtoW = so3::from_rpy(0.05, -0.03, 1.2);
  x.p_BinW = Eigen::Vector3d(3, -4, 0.2);
  x.v_BinW = Eigen::Vector3d(0.7, 0.6, 0.02);
  x.b_g = Eigen::Vector3d(1e-3, -2e-3, 5e-4);
  x.b_a = Eigen::Vector3d(0.02, -0.01, 0.03);
  return x;
}

// h(x (+) dx) vs h(x) + H dx, by central differences of the residual.
void expect_jacobian(const std::function<Linearized(const NavState&)>& model) {
  const NavState x = some_state();
  const Linearized L = model(x);
  for (int k = 0; k < 15; ++k) {
    Vec15 d = Vec15::Zero();
    d[k] = 1e-6;
    const Eigen::VectorXd rp = model(boxplus(x, d)).r, rm = model(boxplus(x, -d)).r;
    // r = z - h  ->  dh = -(dr)
    const Eigen::VectorXd num = -(rp - rm) / 2e-6;
    EXPECT_LT((num - L.H.col(k)).norm(), 1e-6) << "column " << k;
  }
}

TEST(EkfModels, PositionJacobianMatchesNumeric) {
  PositionFix fix;
  fix.p_inW = Eigen::Vector3d(3, -4, 1.2);
  expect_jacobian([&](const NavState& x) { return position_model(x, fix, {0.1, 0.2, 1.0}, 0.01); });
  // A late fix (dt < 0) predicted back with a body rate and an acceleration.
  expect_jacobian([&](const NavState& x) {
    return position_model(x, fix, {0.1, 0.2, 1.0}, -0.03, {0.2, -0.3, 0.5}, {0.4, 0.1, -0.2});
  });
}

TEST(EkfModels, LateFixIsPredictedBackToSecondOrder) {
  // Constant body rate and acceleration: the model of a fix dt in the past
  // must equal the antenna's true position then.
  NavState x;
  x.R_BtoW = so3::exp_R({0.1, -0.05, 0.7});
  x.p_BinW = {1.0, 2.0, 0.3};
  x.v_BinW = {0.8, -0.2, 0.05};
  const Eigen::Vector3d w_B(0.3, -0.2, 0.4), a_W(0.5, 0.2, -0.1), lever(0.1, 0.2, 1.0);
  const double dt = -0.04;
  PositionFix fix;
  fix.p_inW = x.p_BinW + x.v_BinW * dt + 0.5 * dt * dt * a_W + x.R_BtoW * so3::exp_R(w_B * dt) * lever;
  EXPECT_LT(position_model(x, fix, lever, dt, w_B, a_W).r.norm(), 1e-12);
  // The first-order model (no rate, no acceleration) is off by millimetres here.
  EXPECT_GT(position_model(x, fix, lever, dt).r.norm(), 1e-3);
}

TEST(EkfModels, BodyVelocityJacobianMatchesNumeric) {
  expect_jacobian([](const NavState& x) { return body_velocity_model(x, {0.9, 0.0, 0.0}, 0.05, true, 0.05); });
}

TEST(EkfModels, GravityJacobianMatchesNumeric) {
  expect_jacobian([](const NavState& x) { return gravity_model(x, {0.1, -0.2, 9.8}, 0.3); });
}

TEST(EkfModels, ZeroRateJacobianMatchesNumeric) {
  expect_jacobian([](const NavState& x) { return zero_rate_model(x, {1e-3, -2e-3, 3e-3}, 1e-3); });
}

struct EkfRun {
  double rmse_2d = 0.0;
  double anees_p = 0.0;  // position NEES per dof
  std::size_t n = 0;
  Counters counters;
  bool heading = false;
};

EkfRun run_ekf(uint64_t seed, double duration_s, double outlier_at_s = -1.0, EkfConfig cfg = EkfConfig{}) {
  Ekf ekf(cfg);
  test::SynthOptions o;
  o.seed = seed;
  o.duration_s = duration_s;
  std::mt19937_64 rng(seed + 99);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double sf = 0.05;  // fix sigma per axis (x, y); z is poor for 5G geometry
  const double sz = 0.5;
  EkfRun out;
  double se = 0.0, nees = 0.0;
  sim::TruthSample truth;
  test::SynthSink sink;
  sink.truth = [&](const sim::TruthSample& t) { truth = t; };
  sink.imu = [&](const nav::ImuSample& s) { ekf.process_imu(s); };
  sink.odom = [&](const nav::OdomSample& s) { ekf.process_odom(s); };
  sink.ranges = [&](const RangeEpoch& e, const Eigen::Vector3d& pA) {
    PositionFix f;
    f.stamp_ns = e.stamp_ns;
    f.p_inW = pA + Eigen::Vector3d(sf * n01(rng), sf * n01(rng), sz * n01(rng));
    if (outlier_at_s > 0 && std::fabs(time::to_sec(e.stamp_ns) - outlier_at_s) < 0.02) f.p_inW.x() += 5.0;
    f.cov = Eigen::Vector3d(sf * sf, sf * sf, sz * sz).asDiagonal();
    ekf.process_fix(f);
    // score after the heading initialised and settled, at the fix stamps
    if (ekf.heading_initialised() && time::to_sec(e.stamp_ns) > 15.0 && truth.stamp_ns == e.stamp_ns) {
      const Eigen::Vector3d err = ekf.nav().p_BinW - truth.p_BinW;
      se += err.head<2>().squaredNorm();
      const Eigen::Matrix2d P = ekf.covariance().block<2, 2>(kP, kP);
      nees += err.head<2>().dot(P.ldlt().solve(err.head<2>())) / 2.0;
      ++out.n;
    }
  };
  test::run_synthetic(o, sink);
  out.rmse_2d = std::sqrt(se / static_cast<double>(std::max<std::size_t>(out.n, 1)));
  out.anees_p = nees / static_cast<double>(std::max<std::size_t>(out.n, 1));
  out.counters = ekf.counters();
  out.heading = ekf.heading_initialised();
  return out;
}

TEST(Ekf, ConvergesOnSyntheticFixes) {
  const EkfRun r = run_ekf(1, 60.0);
  RecordProperty("rmse_2d_m", std::to_string(r.rmse_2d));
  std::printf("EKF 2D RMSE %.4f m over %zu fixes; %s\n", r.rmse_2d, r.n, r.counters.summary().c_str());
  EXPECT_TRUE(r.heading);
  EXPECT_GT(r.n, 1000u);
  EXPECT_LT(r.rmse_2d, 0.05);  // fixes are 5 cm per axis (7 cm 2D): the filter beats them
}

TEST(Ekf, GatesAnOutlierFix) {
  const EkfRun r = run_ekf(2, 30.0, 25.0);
  EXPECT_GE(r.counters.get(Stream::Fix, Reason::Gated), 1u);
  EXPECT_LT(r.rmse_2d, 0.05);
}

// Odometry that arrives ahead of the IMU samples of its time (a DDS burst
// delivers a quantum's odometry before its IMU samples) waits until the
// prediction reaches its stamp, so the filter ends exactly where it ends
// when the same samples arrive in time order.
TEST(Ekf, OdometryAheadOfTheImuIsAppliedAtItsStamp) {
  Ekf ekf(EkfConfig{});
  std::vector<nav::ImuSample> imu;
  test::SynthOptions o;
  o.duration_s = 21.0;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n01(0.0, 1.0);
  test::SynthSink sink;
  sink.imu = [&](const nav::ImuSample& s) {
    if (time::to_sec(s.stamp_ns) < 20.0)
      ekf.process_imu(s);
    else
      imu.push_back(s);
  };
  sink.odom = [&](const nav::OdomSample& s) {
    if (time::to_sec(s.stamp_ns) < 20.0) ekf.process_odom(s);
  };
  sink.ranges = [&](const RangeEpoch& e, const Eigen::Vector3d& pA) {
    if (time::to_sec(e.stamp_ns) >= 20.0) return;
    ekf.process_fix(test::noisy_fix(e.stamp_ns, pA, rng, n01));
  };
  test::run_synthetic(o, sink);
  ASSERT_TRUE(ekf.heading_initialised());
  ASSERT_GE(imu.size(), 70u);
  // A velocity 0.25 s ahead (past the odometry update period of 0.2 s, so it
  // is due whenever the last update was), 0.08 m/s off the motion, so it
  // matters.
  nav::OdomSample odom;
  odom.stamp_ns = imu[50].stamp_ns;
  odom.v_B = ekf.nav().R_BtoW.transpose() * ekf.nav().v_BinW + Eigen::Vector3d(0.08, 0.0, 0.0);
  odom.v_sigma_mps = 0.05;
  Ekf early = ekf, in_order = ekf, at_filter_time = ekf;
  early.process_odom(odom);  // before the IMU samples of its time
  EXPECT_EQ(early.nav().v_BinW, ekf.nav().v_BinW) << "applied before the prediction reached its stamp";
  for (int k = 0; k < 70; ++k) {
    early.process_imu(imu[static_cast<std::size_t>(k)]);
    in_order.process_imu(imu[static_cast<std::size_t>(k)]);
    if (k == 50) in_order.process_odom(odom);
  }
  EXPECT_EQ(in_order.counters().accepted_of(Stream::Odom), ekf.counters().accepted_of(Stream::Odom) + 1);
  EXPECT_EQ(early.nav().p_BinW, in_order.nav().p_BinW);
  EXPECT_EQ(early.nav().v_BinW, in_order.nav().v_BinW);
  EXPECT_EQ(early.counters().accepted_of(Stream::Odom), in_order.counters().accepted_of(Stream::Odom));
  // Applied on arrival instead (the old behaviour), the same velocity lands
  // 20 ms early and the state differs.
  nav::OdomSample now = odom;
  now.stamp_ns = imu[46].stamp_ns;
  for (int k = 0; k < 70; ++k) {
    at_filter_time.process_imu(imu[static_cast<std::size_t>(k)]);
    if (k == 46) at_filter_time.process_odom(now);
  }
  EXPECT_EQ(at_filter_time.counters().accepted_of(Stream::Odom), in_order.counters().accepted_of(Stream::Odom));
  EXPECT_GT((at_filter_time.nav().p_BinW - in_order.nav().p_BinW).norm(), 1e-6);
}

TEST(Ekf, PositionNeesInsideChiSquareBand) {
  // Monte Carlo over seeds: the time-and-run averaged NEES (per dof).
  const int runs = 6;
  double sum = 0.0;
  for (int k = 0; k < runs; ++k) sum += run_ekf(100 + k, 30.0).anees_p;
  const double anees = sum / runs;
  const auto [lo, hi] = anees_band_95(2.0 * runs);
  std::printf("EKF position ANEES %.3f, 95%% band [%.3f, %.3f]\n", anees, lo, hi);
  RecordProperty("anees", std::to_string(anees));
  EXPECT_GT(anees, lo);
  EXPECT_LT(anees, hi);
}

// Roll/pitch handed over at start-up (0.5 s after the heading initialised, as
// the smoother takes it): the error must match the reported covariance over
// seeds. Before the heading is known the fixes must not move roll/pitch or
// the biases (docs/estimation.md, "Heading initialisation"); when they did,
// this ANEES was 1.70 (seed 203: 4.3, seed 204: 4.9) against the band's 1.55.
TEST(Ekf, TiltAtHeadingInitIsConsistentOverSeeds) {
  const int runs = 16;
  double sum = 0.0;
  for (int k = 0; k < runs; ++k) {
    Ekf ekf(EkfConfig{});
    test::SynthOptions o;
    o.seed = 200 + static_cast<uint64_t>(k);
    o.duration_s = 12.0;
    std::mt19937_64 rng(o.seed + 99);
    std::normal_distribution<double> n01(0.0, 1.0);
    sim::TruthSample truth;
    time::Ns heading_ns = -1;
    double nees = -1.0;
    test::SynthSink sink;
    sink.truth = [&](const sim::TruthSample& t) { truth = t; };
    sink.imu = [&](const nav::ImuSample& s) {
      ekf.process_imu(s);
      if (nees >= 0.0 || heading_ns < 0 || truth.stamp_ns != s.stamp_ns || time::to_sec(s.stamp_ns - heading_ns) < 0.5)
        return;
      const Eigen::Vector3d d = so3::log_R(ekf.nav().R_BtoW.transpose() * truth.q_BtoW.toRotationMatrix());
      const Eigen::Matrix2d P = ekf.covariance().block<2, 2>(kTh, kTh);
      nees = d.head<2>().dot(P.ldlt().solve(d.head<2>())) / 2.0;
    };
    sink.odom = [&](const nav::OdomSample& s) { ekf.process_odom(s); };
    sink.ranges = [&](const RangeEpoch& e, const Eigen::Vector3d& pA) {
      ekf.process_fix(test::noisy_fix(e.stamp_ns, pA, rng, n01));
      if (heading_ns < 0 && ekf.heading_initialised()) heading_ns = e.stamp_ns;
    };
    test::run_synthetic(o, sink);
    ASSERT_GE(nees, 0.0) << "seed " << o.seed << ": no heading";
    std::printf("  seed %d: tilt NEES/dof at hand-over %.2f\n", static_cast<int>(o.seed), nees);
    sum += nees;
  }
  const double anees = sum / runs;
  const auto [lo, hi] = anees_band_95(2.0 * runs);
  std::printf("EKF tilt ANEES at hand-over %.3f, 95%% band [%.3f, %.3f]\n", anees, lo, hi);
  RecordProperty("anees_tilt", std::to_string(anees));
  EXPECT_LT(anees, hi);
}

TEST(Ekf, RejectsNaNOutOfOrderAndHandlesGaps) {
  Ekf ekf(EkfConfig{});
  nav::ImuSample s;
  s.f_B = Eigen::Vector3d(0, 0, 9.80665);
  for (int k = 0; k < 100; ++k) {
    s.stamp_ns = k * 5'000'000;
    ekf.process_imu(s);
  }
  PositionFix f;
  f.stamp_ns = 495'000'000;
  f.p_inW = Eigen::Vector3d(0, 0, 1);
  f.cov = Eigen::Matrix3d::Identity() * 0.01;
  ekf.process_fix(f);
  ASSERT_TRUE(ekf.initialised());
  nav::ImuSample bad = s;
  bad.stamp_ns += 5'000'000;
  bad.f_B.x() = std::nan("");
  ekf.process_imu(bad);         // NaN
  ekf.process_imu(s);           // same stamp: out of order
  s.stamp_ns += 1'500'000'000;  // 1.5 s gap
  ekf.process_imu(s);
  PositionFix nanfix = f;
  nanfix.stamp_ns = s.stamp_ns;
  nanfix.cov(0, 0) = std::nan("");
  ekf.process_fix(nanfix);
  PositionFix badcov = f;
  badcov.stamp_ns = s.stamp_ns;
  badcov.cov(0, 0) = -1.0;
  ekf.process_fix(badcov);
  nav::OdomSample o;
  o.stamp_ns = s.stamp_ns;
  o.v_sigma_mps = 0.0;
  ekf.process_odom(o);
  const Counters& c = ekf.counters();
  EXPECT_EQ(c.get(Stream::Imu, Reason::NonFinite), 1u);
  EXPECT_EQ(c.get(Stream::Imu, Reason::OutOfOrder), 1u);
  EXPECT_EQ(c.get(Stream::Imu, Reason::ImuGap), 1u);
  EXPECT_EQ(c.get(Stream::Fix, Reason::NonFinite), 1u);
  EXPECT_EQ(c.get(Stream::Fix, Reason::BadCovariance), 1u);
  EXPECT_EQ(c.get(Stream::Odom, Reason::BadCovariance), 1u);
  EXPECT_TRUE(ekf.nav().p_BinW.allFinite());
  EXPECT_TRUE(ekf.covariance().allFinite());
  EXPECT_FALSE(c.summary().empty());
}

TEST(Ekf, TwoDModeHoldsHeightAndStillConverges) {
  EkfConfig cfg;
  cfg.two_d_mode = true;
  const EkfRun r = run_ekf(3, 40.0, -1.0, cfg);
  EXPECT_TRUE(r.heading);
  EXPECT_LT(r.rmse_2d, 0.06);
}

TEST(EkfConfig, RefusesZeroOrNonsenseImuNoise) {
  const auto bad = config::Node::from_string("pose_fusion:\n  accelerometer_noise_density: 0\n", "t.yaml");
  try {
    parse_ekf_config(bad);
    FAIL() << "no ConfigError";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("accelerometer_noise_density"), std::string::npos);
  }
  const auto typo = config::Node::from_string("pose_fusion:\n  gyro_noise: 1e-4\n", "t.yaml");
  EXPECT_THROW(parse_ekf_config(typo), config::ConfigError);
  const auto ok =
      config::Node::from_string("pose_fusion:\n  two_d_mode: true\n  antenna_lever_arm_m: [0, 0, 0.8]\n", "t.yaml");
  EXPECT_NEAR(parse_ekf_config(ok).p_AinB.z(), 0.8, 1e-12);
  const auto sig0 = config::Node::from_string("pose_fusion:\n  heading_init_max_sigma_rad: 0\n", "t.yaml");
  EXPECT_THROW(parse_ekf_config(sig0), config::ConfigError);
  const auto gone = config::Node::from_string("pose_fusion:\n  heading_init_distance_m: 2\n", "t.yaml");
  EXPECT_THROW(parse_ekf_config(gone), config::ConfigError);
}

TEST(Chi2, QuantilesMatchTables) {
  EXPECT_NEAR(chi2_quantile(0.999, 1), 10.828, 1e-3);
  EXPECT_NEAR(chi2_quantile(0.999, 3), 16.266, 1e-3);
  EXPECT_NEAR(chi2_quantile(0.95, 2), 5.991, 1e-3);
  const auto band = anees_band_95(16);  // chi^2(16): 6.908, 28.845
  EXPECT_NEAR(band.lo, 6.908 / 16, 1e-4);
  EXPECT_NEAR(band.hi, 28.845 / 16, 1e-4);
}

// One synthetic run for the heading initialisation: the fixes are the truth
// antenna plus N(0, sigma_k^2) per horizontal axis, sigma_k = sigma_of(k) for
// the k-th fix, with that covariance reported. Returns the heading's NEES and
// time at its initialisation (-1 if none) and its error at the end.
struct HeadingRun {
  double nees = -1.0;
  double t_init_s = -1.0;
  double err_end_rad = 0.0;
};

HeadingRun run_heading_init(uint64_t seed, double duration_s, const std::function<double(int)>& sigma_of) {
  Ekf ekf(EkfConfig{});
  test::SynthOptions o;
  o.seed = seed;
  o.duration_s = duration_s;
  std::mt19937_64 rng(o.seed + 99);
  std::normal_distribution<double> n01(0.0, 1.0);
  sim::TruthSample truth;
  HeadingRun out;
  int i = 0;
  auto yaw_err = [&] {
    const double d = so3::yaw_of(ekf.nav().R_BtoW) - so3::yaw_of(truth.q_BtoW.toRotationMatrix());
    return std::atan2(std::sin(d), std::cos(d));
  };
  test::SynthSink sink;
  sink.truth = [&](const sim::TruthSample& t) { truth = t; };
  sink.imu = [&](const nav::ImuSample& s) { ekf.process_imu(s); };
  sink.odom = [&](const nav::OdomSample& s) { ekf.process_odom(s); };
  sink.ranges = [&](const RangeEpoch& e, const Eigen::Vector3d& pA) {
    const double sf = sigma_of(i++);
    PositionFix f;
    f.stamp_ns = e.stamp_ns;
    f.p_inW = pA + Eigen::Vector3d(sf * n01(rng), sf * n01(rng), 0.5 * n01(rng));
    f.cov = Eigen::Vector3d(sf * sf, sf * sf, 0.25).asDiagonal();
    ekf.process_fix(f);
    if (out.nees < 0.0 && ekf.heading_initialised()) {
      const double d = yaw_err();
      out.nees = d * d / ekf.covariance()(kTh + 2, kTh + 2);
      out.t_init_s = time::to_sec(e.stamp_ns);
    }
    if (truth.stamp_ns == e.stamp_ns) out.err_end_rad = yaw_err();
  };
  test::run_synthetic(o, sink);
  return out;
}

// Heading initialisation on noisy fixes (0.9 m white noise per axis, about the
// `paper` profile's fr1 fixes, honest covariance), over seeds: the heading
// error at initialisation must match the sigma the filter claims for it
// (NEES inside the chi^2 band), and the heading must be right afterwards.
// Before the fit's own sigma decided (docs/estimation.md, "Heading
// initialisation on noisy fixes"), the heading was taken after 2 m between
// the first and the last noisy fix, with a sigma divided by the
// noise-inflated fitted speed: on these seeds ANEES 6.84, and 9 of 16 seeds
// were 6-59 degrees off at 30 s.
TEST(Ekf, HeadingInitOnNoisyFixesIsConsistentOverSeeds) {
  constexpr double kDeg = 0.017453292519943295;
  const int runs = 16;
  double sum = 0.0;
  for (int k = 0; k < runs; ++k) {
    const uint64_t seed = 300 + static_cast<uint64_t>(k);
    const HeadingRun r = run_heading_init(seed, 30.0, [](int) { return 0.9; });
    ASSERT_GE(r.nees, 0.0) << "seed " << seed << ": no heading";
    std::printf("  seed %d: heading NEES at init %.2f, error at the end %.2f deg\n", static_cast<int>(seed), r.nees,
                r.err_end_rad / kDeg);
    EXPECT_LT(r.nees, 16.0) << "seed " << seed << ": more than 4 sigma off at init";
    EXPECT_LT(std::fabs(r.err_end_rad), 5.0 * kDeg) << "seed " << seed;
    sum += r.nees;
  }
  const double anees = sum / runs;
  const auto [lo, hi] = anees_band_95(runs);
  std::printf("EKF heading ANEES at init %.3f, 95%% band [%.3f, %.3f]\n", anees, lo, hi);
  RecordProperty("anees_heading_init", std::to_string(anees));
  EXPECT_GT(anees, lo);
  EXPECT_LT(anees, hi);
}

// A receiver that de-weights NLoS ranges reports fixes from decimetres to tens
// of metres (nav/nlos_weighting.hpp). The heading fit weighs each fix by its
// reported variance: interleaved 8 m fixes must not hide the good ones (a
// plain fit with their mean variance never reaches the heading threshold in
// 30 s), and the heading it takes must be consistent with its sigma.
TEST(Ekf, HeadingInitWeighsEachFixByItsVariance) {
  const int runs = 8;
  for (int k = 0; k < runs; ++k) {
    const uint64_t seed = 500 + static_cast<uint64_t>(k);
    const HeadingRun r = run_heading_init(seed, 30.0, [](int i) { return i % 2 == 0 ? 0.5 : 8.0; });
    ASSERT_GE(r.nees, 0.0) << "seed " << seed << ": no heading in 30 s";
    EXPECT_LT(r.nees, 16.0) << "seed " << seed << ": more than 4 sigma off at init";
  }
}

// At rest (the wheels say no speed and no turn) the gyro measures its own
// bias: the z bias, which nothing else observes before the heading is known
// and which turns the dead-reckoned track the heading fit uses, is learnt.
// A turn on the spot is not rest.
TEST(Ekf, ZeroRateAtRestLearnsTheGyroZBias) {
  for (const double turn : {0.0, 0.03}) {
    Ekf ekf(EkfConfig{});
    std::mt19937_64 rng(11);
    std::normal_distribution<double> n01(0.0, 1.0);
    const double b_z = 1.5e-3, sw = 2e-4 * std::sqrt(200.0);
    for (int k = 0; k <= 2000; ++k) {  // 10 s at 200 Hz
      const time::Ns t = time::from_sec(k * 0.005);
      nav::ImuSample imu;
      imu.stamp_ns = t;
      imu.f_B = Eigen::Vector3d(0.0, 0.0, 9.80665) + 0.01 * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
      imu.w_B = Eigen::Vector3d(sw * n01(rng), sw * n01(rng), turn + b_z + sw * n01(rng));
      ekf.process_imu(imu);
      if (k % 4 == 0) {
        nav::OdomSample o;
        o.stamp_ns = t;
        o.v_B = Eigen::Vector3d(0.01 * n01(rng), 0.0, 0.0);
        o.w_B = Eigen::Vector3d(0.0, 0.0, turn + 0.005 * n01(rng));
        o.v_sigma_mps = 0.05;
        o.w_sigma_radps = 0.02;
        ekf.process_odom(o);
      }
      if (k == 20) ekf.process_fix(test::noisy_fix(t, Eigen::Vector3d(0.0, 0.0, 1.0), rng, n01));
    }
    const double sig = std::sqrt(ekf.covariance()(kBg + 2, kBg + 2));
    const double err = ekf.nav().b_g.z() - b_z;
    std::printf("  turn %.2f rad/s: b_g,z error %.2e rad/s, sigma %.2e\n", turn, err, sig);
    if (turn == 0.0) {
      EXPECT_LT(sig, 2e-4) << "the prior's 2e-3 rad/s: nothing learnt at rest";
      EXPECT_LT(std::fabs(err), 3.0 * sig);
    } else {
      EXPECT_GT(sig, 1.5e-3) << "a turn on the spot taken as rest";
      EXPECT_LT(std::fabs(ekf.nav().b_g.z()), 1e-3) << "the bias pulled toward the turn rate";
    }
  }
}

// Fixes of 3 m: a straight segment of the track is too short for a heading
// of 0.06 rad; the dead-reckoned track (odometry along the gyro heading) keeps
// every fix through the turns. The heading must come, and be consistent.
TEST(Ekf, HeadingInitUsesTheWholeTurningTrack) {
  const int runs = 8;
  double sum = 0.0, latest = 0.0;
  for (int k = 0; k < runs; ++k) {
    const uint64_t seed = 700 + static_cast<uint64_t>(k);
    const HeadingRun r = run_heading_init(seed, 120.0, [](int) { return 3.0; });
    std::printf("  seed %d: heading at %.1f s, NEES %.2f\n", static_cast<int>(seed), r.t_init_s, r.nees);
    ASSERT_GE(r.nees, 0.0) << "seed " << seed << ": no heading in 120 s";
    EXPECT_LT(r.nees, 16.0) << "seed " << seed << ": more than 4 sigma off at init";
    sum += r.nees;
    latest = std::max(latest, r.t_init_s);
  }
  // Measured: every seed at 15.7-16.9 s (the robot leaves at 5 s), ANEES
  // 0.98; the straight-segment fit it replaced took 38.4-44.0 s, ANEES 0.19.
  const double anees = sum / runs;
  const auto [lo, hi] = anees_band_95(runs);
  std::printf("heading ANEES at init %.2f, 95%% band [%.2f, %.2f], latest init %.1f s\n", anees, lo, hi, latest);
  EXPECT_LT(latest, 22.0);
  EXPECT_GT(anees, lo);
  EXPECT_LT(anees, hi);
}

}  // namespace
}  // namespace nr5g
