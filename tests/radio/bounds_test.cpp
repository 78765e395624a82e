// The ToA bound and the geometry bound (PEB/DOP) at the paper's layout.
#include <gtest/gtest.h>

#include "nr5g/radio/bounds.hpp"
#include "radio_test_util.hpp"

using namespace nr5g::radio;

TEST(ToaBound, FlatPrsSpectrumMatchesBriefTable) {
  const Numerology num = make_numerology(60, 2048, 132, 3.5e9);
  PrsResource res;  // 132 PRBs, K = 6, L = 6
  const double beta = rms_bandwidth_hz(res, num);
  EXPECT_NEAR(beta, num.bandwidth_hz() / std::sqrt(12.0), 1e-3 * beta);
  const double expected[] = {1.23, 0.39, 0.12, 0.039};  // radio.md, 95 MHz row
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(range_crlb_m(beta, db_to_linear(10.0 * i)), expected[i], 0.03 * expected[i]);
  PrsResource fr2;
  fr2.n_prb = 264;
  const double b2 = rms_bandwidth_hz(fr2, make_numerology(120, 4096, 264, 29.5e9));
  EXPECT_NEAR(range_crlb_m(b2, db_to_linear(20.0)), 0.031, 0.001);
}

TEST(GeometryBound, PaperLayoutDop) {
  const auto g = test::paper_gnbs();
  const Eigen::Vector3d p(0, 0, 1);
  const Dop toa = dilution_of_precision(g, p, false);
  EXPECT_NEAR(toa.hdop, 0.91, 0.03);
  EXPECT_GT(toa.vdop, 10.0);  // z nearly unobservable (all gNBs at 25 m)
  const Dop z_fixed = dilution_of_precision(g, p, false, 1e-3);
  EXPECT_NEAR(z_fixed.hdop, 0.91, 0.03);
  const Dop tdoa_free = dilution_of_precision(g, p, true);
  EXPECT_GT(tdoa_free.hdop, 2.0);
  const Dop tdoa_z = dilution_of_precision(g, p, true, 1e-3);
  EXPECT_LT(tdoa_z.hdop, 1.1);
}

TEST(GeometryBound, PebScalesWithSigma) {
  const auto g = test::paper_gnbs();
  const Eigen::Vector3d p(20, -10, 1);
  const GeometryBound a = position_bound(g, std::vector<double>(5, 0.1), p, false, 0.5);
  const GeometryBound b = position_bound(g, std::vector<double>(5, 0.2), p, false, 1.0);
  ASSERT_TRUE(a.observable);
  EXPECT_NEAR(b.peb_m, 2.0 * a.peb_m, 1e-9);
  EXPECT_NEAR(a.heb_m * a.heb_m + a.veb_m * a.veb_m, a.peb_m * a.peb_m, 1e-12);
}
