// Every factor's Jacobian against central differences on the manifold.
#include <algorithm>
#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "jacobian_check.hpp"
#include "nr5g/factor_graph/imu_factor.hpp"
#include "nr5g/factor_graph/linear_prior.hpp"
#include "nr5g/factor_graph/odom_factor.hpp"
#include "nr5g/factor_graph/position_factor.hpp"
#include "nr5g/factor_graph/range_factor.hpp"
#include "nr5g/factor_graph/so3_manifold.hpp"
#include "nr5g/nav/so3.hpp"

namespace nr5g {
namespace {

using factor_graph::Preintegration;
namespace so3 = nav::so3;

// The manifold of each parameter block, as the smoother registers them.
const factor_graph::So3Manifold kSo3;
const ceres::Manifold* const kR = &kSo3;    // a rotation (quaternion) block
const ceres::Manifold* const kE = nullptr;  // a Euclidean block

struct State {
  double q[4], p[3], v[3], b[6];
  explicit State(int seed) {
    std::srand(static_cast<unsigned>(seed));
    const Eigen::Quaterniond qq = so3::exp_q(Eigen::Vector3d::Random() * 1.5);
    Eigen::Map<Eigen::Quaterniond> qm(q);
    qm = qq;
    Eigen::Map<Eigen::Vector3d> pp(p), vv(v);
    pp = Eigen::Vector3d::Random() * 20.0;
    vv = Eigen::Vector3d::Random();
    Eigen::Map<Eigen::Matrix<double, 6, 1>> bb(b);
    bb = Eigen::Matrix<double, 6, 1>::Random() * 0.05;
  }
};

std::shared_ptr<Preintegration> some_preintegration() {
  nav::ImuNoise n;
  auto pre = std::make_shared<Preintegration>(n, Eigen::Vector3d(0.01, -0.02, 0.005), Eigen::Vector3d(0.1, 0.05, -0.1));
  for (int k = 0; k < 40; ++k) {
    const double t = k * 0.005;
    const Eigen::Vector3d f0(0.3 * std::sin(t), 0.2, 9.8), f1(0.3 * std::sin(t + 0.005), 0.21, 9.81);
    const Eigen::Vector3d w0(0.1, -0.05, 0.3 * std::cos(t)), w1(0.11, -0.05, 0.3 * std::cos(t + 0.005));
    pre->integrate(0.005, f0, w0, f1, w1);
  }
  return pre;
}

TEST(ImuFactor, JacobianMatchesNumeric) {
  auto pre = some_preintegration();
  const factor_graph::ImuFactor f(pre);
  State a(1), b(2);
  // bring j near the prediction so the residual is small but not zero
  const nav::NavState xi{Eigen::Map<Eigen::Quaterniond>(a.q).toRotationMatrix(), Eigen::Map<Eigen::Vector3d>(a.p),
                         Eigen::Map<Eigen::Vector3d>(a.v), Eigen::Map<Eigen::Vector3d>(a.b),
                         Eigen::Map<Eigen::Vector3d>(a.b + 3)};
  const auto xj = pre->predict(xi);
  Eigen::Map<Eigen::Quaterniond> qb(b.q);
  qb = Eigen::Quaterniond(xj.R_BtoW * so3::exp_R(Eigen::Vector3d(0.02, -0.01, 0.03)));
  Eigen::Map<Eigen::Vector3d> pb(b.p);
  pb = xj.p_BinW + Eigen::Vector3d(0.1, 0.0, -0.05);
  std::vector<double*> x{a.q, a.p, a.v, a.b, b.q, b.p, b.v, b.b};
  // residuals are whitened (sigma ~ 1e-4): compare relative to their scale
  EXPECT_LT(test::jacobian_error(f, x, {kR, kE, kE, kE, kR, kE, kE, kE}, 1e-7), 2e-3);
}

// The checker itself: a Jacobian off by 1 % in one block must fail it.
class SkewedJacobian : public ceres::CostFunction {
 public:
  SkewedJacobian(const ceres::CostFunction& f, std::size_t block) : f_(f), block_(block) {
    set_num_residuals(f.num_residuals());
    *mutable_parameter_block_sizes() = f.parameter_block_sizes();
  }
  bool Evaluate(double const* const* x, double* r, double** J) const override {
    if (!f_.Evaluate(x, r, J)) return false;
    if (J && J[block_])
      for (int i = 0; i < num_residuals() * parameter_block_sizes()[block_]; ++i) J[block_][i] *= 1.01;
    return true;
  }

 private:
  const ceres::CostFunction& f_;
  std::size_t block_;
};

TEST(JacobianCheck, CatchesAOnePercentError) {
  State s(3);
  nav::RangeMeasurement m{2, Eigen::Vector3d(800, -800, 25), 1130.0, 0.05};
  const factor_graph::RangeFactor toa(m, Eigen::Vector3d(0.1, -0.2, 1.0), false);
  for (std::size_t block : {0u, 1u}) {
    const SkewedJacobian bad(toa, block);
    EXPECT_GT(test::jacobian_error(bad, {s.q, s.p}, {kR, kE}), 1e-3) << "block " << block;
  }
}

TEST(RangeFactor, JacobianMatchesNumericToaAndTdoa) {
  State s(3);
  nav::RangeMeasurement m{2, Eigen::Vector3d(800, -800, 25), 1130.0, 0.05};
  const factor_graph::RangeFactor toa(m, Eigen::Vector3d(0.1, -0.2, 1.0), false);
  EXPECT_LT(test::jacobian_error(toa, {s.q, s.p}, {kR, kE}), 1e-5);
  double c[1] = {3.0};
  const factor_graph::RangeFactor tdoa(m, Eigen::Vector3d(0.1, -0.2, 1.0), true);
  EXPECT_LT(test::jacobian_error(tdoa, {s.q, s.p, c}, {kR, kE, kE}), 1e-5);
}

TEST(NlosMixtureRangeFactor, TakesTheLikelierComponentWithItsJacobianAndCost) {
  State s(3);
  const Eigen::Vector3d lever(0.1, -0.2, 1.0), g(800, -800, 25);
  double r0 = 0.0;  // the geometric range at the state (σ 1 m: r = e)
  {
    const factor_graph::RangeFactor f({2, g, 0.0, 1.0}, lever, false);
    const double* par[] = {s.q, s.p};
    f.Evaluate(par, &r0, nullptr);
  }
  const double sigma = 0.3, mean = 15.0, sigma_n = 20.0;
  const double* par[] = {s.q, s.p};
  for (const double score : {0.05, 0.5, 0.95})
    for (const double late_m : {0.0, 0.5, 3.0, 15.0, 40.0}) {  // how much longer the range is than the geometry
      const nav::RangeMeasurement m{2, g, r0 + late_m, sigma, score};
      const factor_graph::NlosMixtureRangeFactor f(m, lever, false, score, mean, sigma_n);
      ASSERT_EQ(f.num_residuals(), 2);
      // Row 0 is the taken component's whitened RangeFactor row, row 1 zero.
      // Against numeric differences where the component cannot switch within
      // the checker's steps (its Ridders steps reach past a nearby switch).
      const bool far_from_switch = late_m >= 3.0 || score < 0.1;
      if (far_from_switch) {
        EXPECT_LT(test::jacobian_error(f, {s.q, s.p}, {kR, kE}), 1e-5) << score << " " << late_m;
      }
      {
        const factor_graph::RangeFactor plain(m, lever, false);
        double r_plain = 0.0, jq_p[4], jp_p[3], res2[2], jq[8], jp[6];
        double* jp_plain[] = {jq_p, jp_p};
        double* jm[] = {jq, jp};
        plain.Evaluate(par, &r_plain, jp_plain);
        f.Evaluate(par, res2, jm);
        const double scale = f.nlos_at(par) ? sigma / sigma_n : 1.0;
        for (int i = 0; i < 4; ++i) EXPECT_NEAR(jq[i], scale * jq_p[i], 1e-12) << i;
        for (int i = 0; i < 3; ++i) EXPECT_NEAR(jp[i], scale * jp_p[i], 1e-12) << i;
        for (int i = 4; i < 8; ++i) EXPECT_EQ(jq[i], 0.0);
        for (int i = 3; i < 6; ++i) EXPECT_EQ(jp[i], 0.0);
      }
      // The cost is the taken component's negative log-likelihood, and the
      // taken one is the smaller; both up to the same constant.
      const double nll_los = 0.5 * std::pow(late_m / sigma, 2) - std::log((1.0 - score) / sigma);
      const double nll_nlos = 0.5 * std::pow((late_m - mean) / sigma_n, 2) - std::log(score / sigma_n);
      const double l_max = std::max(std::log((1.0 - score) / sigma), std::log(score / sigma_n));
      double res[2];
      f.Evaluate(par, res, nullptr);
      EXPECT_NEAR(0.5 * (res[0] * res[0] + res[1] * res[1]), std::min(nll_los, nll_nlos) + l_max, 1e-6)
          << score << " " << late_m;
      EXPECT_EQ(f.nlos_at(par), nll_nlos < nll_los) << score << " " << late_m;
    }
  // A range on its geometry is LoS even when the receiver is fairly sure it
  // is not; one 15 m long is NLoS even when the receiver thinks it is LoS.
  EXPECT_FALSE(factor_graph::NlosMixtureRangeFactor({2, g, r0, sigma}, lever, false, 0.9, mean, sigma_n).nlos_at(par));
  EXPECT_TRUE(
      factor_graph::NlosMixtureRangeFactor({2, g, r0 + 15.0, sigma}, lever, false, 0.05, mean, sigma_n).nlos_at(par));
}

TEST(PositionFactor, JacobianMatchesNumericAntennaPlanarAndBase) {
  State s(4);
  nav::PositionFix fix;
  fix.p_inW = Eigen::Vector3d(1, 2, 3);
  fix.cov << 0.01, 0.002, 0, 0.002, 0.02, 0.001, 0, 0.001, 0.5;
  for (const bool planar : {false, true})
    for (const auto pt : {nav::FixPoint::Antenna, nav::FixPoint::Base}) {
      fix.planar = planar;
      fix.point = pt;
      std::unique_ptr<ceres::CostFunction> f(
          factor_graph::PositionResidual::create(fix, Eigen::Vector3d(0, 0, 1), 0.013));
      EXPECT_EQ(f->num_residuals(), planar ? 2 : 3);
      EXPECT_LT(test::jacobian_error(*f, {s.q, s.p, s.v}, {kR, kE, kE}), 1e-5);
    }
}

TEST(OdomFactor, JacobianMatchesNumericNonholonomicAndFull) {
  State s(5);
  for (const bool nh : {kR, kE}) {
    std::unique_ptr<ceres::CostFunction> f(
        factor_graph::OdomResidual::create(Eigen::Vector3d(0.8, 0.01, -0.02), 0.05, nh, 0.05));
    EXPECT_LT(test::jacobian_error(*f, {s.q, s.v}, {kR, kE}), 1e-5);
  }
}

TEST(LinearPrior, JacobianMatchesNumericAwayFromLinearisationPoint) {
  State s(6);
  std::vector<factor_graph::PriorBlock> blocks{{s.q, true, 4}, {s.p, false, 3}, {s.b, false, 6}};
  Eigen::MatrixXd J = Eigen::MatrixXd::Random(12, 12);
  Eigen::VectorXd r0 = Eigen::VectorXd::Random(12);
  const factor_graph::LinearPrior f(blocks, J, r0);
  // move away from x0 so that Jr^-1 is not the identity
  Eigen::Map<Eigen::Quaterniond> q(s.q);
  q = (q * so3::exp_q(Eigen::Vector3d(0.3, -0.2, 0.4))).normalized();
  s.p[0] += 0.5;
  EXPECT_LT(test::jacobian_error(f, {s.q, s.p, s.b}, {kR, kE, kE}), 1e-5);
}

TEST(So3Manifold, PlusMinusRoundTripAndPlusJacobianMatchesNumeric) {
  factor_graph::So3Manifold m;
  const Eigen::Quaterniond q = so3::exp_q(Eigen::Vector3d(0.4, -1.0, 2.0));
  const Eigen::Vector3d d(0.3, 0.2, -0.5);
  Eigen::Quaterniond y;
  m.Plus(q.coeffs().data(), d.data(), y.coeffs().data());
  Eigen::Vector3d back;
  m.Minus(y.coeffs().data(), q.coeffs().data(), back.data());
  EXPECT_LT((back - d).norm(), 1e-12);
  Eigen::Matrix<double, 4, 3, Eigen::RowMajor> P;
  m.PlusJacobian(q.coeffs().data(), P.data());
  for (int k = 0; k < 3; ++k) {
    const double h = 1e-7;
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[k] = h;
    Eigen::Quaterniond a, b;
    m.Plus(q.coeffs().data(), e.data(), a.coeffs().data());
    e[k] = -h;
    m.Plus(q.coeffs().data(), e.data(), b.coeffs().data());
    EXPECT_LT(((a.coeffs() - b.coeffs()) / (2 * h) - P.col(k)).norm(), 1e-7);
  }
}

}  // namespace
}  // namespace nr5g
