// PRS sequence and mapping against the definitions of TS 38.211 §5.2.1 and
// §7.4.1.7, re-implemented here the plain way (bit arrays, the spec's tables).
#include <gtest/gtest.h>

#include <set>

#include "nr5g/radio/numerology.hpp"
#include "nr5g/radio/prs.hpp"

using namespace nr5g::radio;

namespace {

// §5.2.1 literally: arrays x1, x2 of length Nc + M + 31.
std::vector<int> spec_gold(uint32_t c_init, std::size_t m_pn) {
  const std::size_t nc = 1600, len = nc + m_pn + 31;
  std::vector<int> x1(len, 0), x2(len, 0);
  x1[0] = 1;
  for (int i = 0; i < 31; ++i) x2[static_cast<std::size_t>(i)] = static_cast<int>((c_init >> i) & 1u);
  for (std::size_t n = 0; n + 31 < len; ++n) {
    x1[n + 31] = (x1[n + 3] + x1[n]) % 2;
    x2[n + 31] = (x2[n + 3] + x2[n + 2] + x2[n + 1] + x2[n]) % 2;
  }
  std::vector<int> c(m_pn);
  for (std::size_t n = 0; n < m_pn; ++n) c[n] = (x1[n + nc] + x2[n + nc]) % 2;
  return c;
}

// §7.4.1.7.2 with plain integer arithmetic.
uint32_t spec_c_init(uint32_t n_id, uint32_t slot, uint32_t l) {
  const unsigned long long two22 = 4194304ull, two10 = 1024ull, two31 = 2147483648ull;
  const unsigned long long v =
      two22 * (n_id / 1024) + two10 * (14ull * slot + l + 1) * (2ull * (n_id % 1024) + 1) + (n_id % 1024);
  return static_cast<uint32_t>(v % two31);
}

// Table 7.4.1.7.3-1 as printed (symbol number within the resource 0..11).
int spec_k_prime(int comb, int s) {
  static const int t2[12] = {0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1};
  static const int t4[12] = {0, 2, 1, 3, 0, 2, 1, 3, 0, 2, 1, 3};
  static const int t6[12] = {0, 3, 1, 4, 2, 5, 0, 3, 1, 4, 2, 5};
  static const int t12[12] = {0, 6, 3, 9, 1, 7, 4, 10, 2, 8, 5, 11};
  switch (comb) {
    case 2:
      return t2[s];
    case 4:
      return t4[s];
    case 6:
      return t6[s];
    default:
      return t12[s];
  }
}

}  // namespace

TEST(PrsSequence, MatchesSpecDefinition) {
  for (uint32_t c_init : {0u, 1u, 12345u, 0x5a5a5a5u, 0x7fffffffu, spec_c_init(4095, 159, 13)}) {
    const auto ours = gold_sequence(c_init, 4000);
    const auto spec = spec_gold(c_init, 4000);
    for (std::size_t n = 0; n < ours.size(); ++n)
      ASSERT_EQ(static_cast<int>(ours[n]), spec[n]) << "c_init " << c_init << " n " << n;
  }
}

TEST(PrsSequence, CinitMatchesSpecFormula) {
  for (uint32_t n_id : {0u, 1u, 101u, 1023u, 1024u, 2047u, 4095u})
    for (uint32_t slot : {0u, 3u, 39u, 159u})
      for (uint32_t l : {0u, 5u, 13u}) EXPECT_EQ(prs_c_init(n_id, slot, l), spec_c_init(n_id, slot, l));
  EXPECT_THROW(prs_c_init(4096, 0, 0), std::invalid_argument);
}

TEST(PrsSequence, QpskMatchesDefinition) {
  const uint32_t ci = spec_c_init(77, 2, 4);
  const auto c = spec_gold(ci, 200);
  const auto r = qpsk_sequence(ci, 100);
  const double a = 1.0 / std::sqrt(2.0);
  for (std::size_t m = 0; m < r.size(); ++m) {
    EXPECT_NEAR(r[m].real(), (1 - 2 * c[2 * m]) * a, 1e-6);
    EXPECT_NEAR(r[m].imag(), (1 - 2 * c[2 * m + 1]) * a, 1e-6);
  }
}

TEST(PrsMapping, MatchesSpecDefinition) {
  for (int comb : {2, 4, 6, 12})
    for (int L : {2, 4, 6, 12}) {
      if (!is_valid_comb_symbols(comb, L)) continue;
      for (int k_offset = 0; k_offset < comb; k_offset += std::max(1, comb / 2)) {
        PrsResource res;
        res.comb = comb;
        res.n_symbols = L;
        res.l_start = 14 - L;
        res.k_offset = k_offset;
        res.n_prb = 24;
        const uint32_t n_id = 1234, slot = 7;
        const auto re = prs_resource_elements(res, n_id, slot);
        const int per = 12 * res.n_prb / comb;
        ASSERT_EQ(re.size(), static_cast<std::size_t>(per * L));
        std::vector<int> hits(static_cast<std::size_t>(12 * res.n_prb), 0);
        std::size_t i = 0;
        for (int s = 0; s < L; ++s) {
          const int l = res.l_start + s;
          const uint32_t ci = spec_c_init(n_id, slot, static_cast<uint32_t>(l));
          const auto c = spec_gold(ci, static_cast<std::size_t>(2 * per));
          for (int m = 0; m < per; ++m, ++i) {
            const int k = m * comb + (k_offset + spec_k_prime(comb, s)) % comb;
            ASSERT_EQ(re[i].k, k);
            ASSERT_EQ(re[i].l, l);
            ASSERT_NEAR(re[i].r.real(), (1 - 2 * c[static_cast<std::size_t>(2 * m)]) / std::sqrt(2.0), 1e-6);
            ASSERT_NEAR(re[i].r.imag(), (1 - 2 * c[static_cast<std::size_t>(2 * m + 1)]) / std::sqrt(2.0), 1e-6);
            ++hits[static_cast<std::size_t>(k)];
          }
        }
        // L >= K and the staggered k': every subcarrier L/K times (no delay aliasing).
        for (int h : hits) EXPECT_EQ(h, L / comb) << "K=" << comb << " L=" << L;
      }
    }
}

TEST(PrsMapping, ValidCombSymbolTable) {
  const std::set<std::pair<int, int>> valid = {{2, 2},  {2, 4}, {2, 6},  {2, 12}, {4, 4},
                                               {4, 12}, {6, 6}, {6, 12}, {12, 12}};
  for (int k = 1; k <= 12; ++k)
    for (int l = 1; l <= 12; ++l) EXPECT_EQ(is_valid_comb_symbols(k, l), valid.count({k, l}) == 1) << k << "," << l;
}

TEST(PrsMapping, RejectsInvalidCombSymbolsNamingTheProblem) {
  auto message = [](PrsResource r) {
    try {
      validate(r);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  PrsResource r;
  r.comb = 4;
  r.n_symbols = 6;
  EXPECT_NE(message(r).find("(K=4, L=6) is not allowed"), std::string::npos) << message(r);
  r.comb = 3;
  EXPECT_NE(message(r).find("K=3"), std::string::npos);
  r = PrsResource{};
  r.l_start = 9;  // 9 + 6 > 14
  EXPECT_NE(message(r).find("l_start"), std::string::npos);
  r = PrsResource{};
  r.k_offset = 6;
  EXPECT_NE(message(r).find("k_offset"), std::string::npos);
  r = PrsResource{};
  r.n_prb = 130;
  EXPECT_NE(message(r).find("steps of 4"), std::string::npos);
  EXPECT_TRUE(message(PrsResource{}).empty());
}

TEST(Numerology, SampleSpacingAndPrsLegality) {
  const Numerology fr1 = make_numerology(60, 2048, 132, 3.5e9);
  EXPECT_NEAR(fr1.sample_rate_hz(), 122.88e6, 1.0);
  EXPECT_NEAR(fr1.range_per_sample_m(), 2.44, 0.005);
  EXPECT_NEAR(fr1.bandwidth_hz(), 95.04e6, 1.0);
  EXPECT_NEAR(make_numerology(120, 4096, 264, 29.5e9).range_per_sample_m(), 0.61, 0.002);
  EXPECT_THROW(make_numerology(240, 4096, 132, 29.5e9), std::invalid_argument);
  EXPECT_NEAR(make_numerology(240, 4096, 132, 29.5e9, true).range_per_sample_m(), 0.305, 0.001);
  EXPECT_THROW(make_numerology(60, 1024, 132, 3.5e9), std::invalid_argument);  // 1584 > 1024
  EXPECT_THROW(make_numerology(45, 2048, 132, 3.5e9), std::invalid_argument);
}
