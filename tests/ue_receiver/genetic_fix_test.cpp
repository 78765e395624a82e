// ue_receiver's GA fix on the generic GA (nr5g/common/genetic.hpp): the fix
// is the one it gave before the refactor (values recorded from the old
// implementation on this seed). The generic GA alone: tests/common.
#include <gtest/gtest.h>

#include "nr5g/ue_receiver/genetic_fix.hpp"

using namespace nr5g;

TEST(Genetic, UeReceiverFixIsUnchangedByTheRefactor) {
  using namespace nr5g::ue_receiver;
  std::vector<RangeMeasurement> r;
  const Eigen::Vector3d truth(12.5, -7.25, 1.0);
  const double g[5][3] = {{800, -800, 25}, {-800, -800, 25}, {1000, 0, 25}, {-700, 700, 25}, {300, 900, 25}};
  std::mt19937_64 nrng(11);
  std::normal_distribution<double> n(0.0, 1.5);
  for (int i = 0; i < 5; ++i) {
    RangeMeasurement m;
    m.gnb_id = static_cast<uint32_t>(i + 1);
    m.p_GinW = Eigen::Vector3d(g[i][0], g[i][1], g[i][2]);
    m.range_m = (truth - m.p_GinW).norm() + n(nrng);
    r.push_back(m);
  }
  std::mt19937_64 rng(42);
  const MlatSolution f = solve_genetic(r, GeneticConfig{}, {0, 0, 1}, rng);
  // Recorded with the pre-refactor genetic_fix.cpp (commit 22a1d5a), -O2.
  EXPECT_DOUBLE_EQ(f.p_UinW.x(), 10.852075942339104);
  EXPECT_DOUBLE_EQ(f.p_UinW.y(), -6.9816063820873184);
  EXPECT_DOUBLE_EQ(f.p_UinW.z(), 4.0988383723871396);
  EXPECT_DOUBLE_EQ(f.cost, 0.89863374672135943);
  EXPECT_EQ(f.iterations, 65);
  EXPECT_DOUBLE_EQ(f.cov_p_m2(0, 0), 0.1737295251599951);
  EXPECT_DOUBLE_EQ(f.cov_p_m2(0, 1), 0.014764756790151426);
  EXPECT_EQ(rng(), 18356419237534927156ull);  // same number of draws
}
