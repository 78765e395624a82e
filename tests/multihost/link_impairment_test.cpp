// The netem-like per-packet impairment (link_impairment.hpp): loss fraction,
// delay range and shape, reordering or FIFO, determinism with a seed, and
// the delay line that holds packets until their time. Tolerances are a few
// standard deviations of the statistic (binomial for the loss, sigma/sqrt(N)
// for a mean): loose enough for any seed, tight enough that a wrong
// parameter or a wrong formula fails.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "link_impairment.hpp"

namespace {

using nr5g::test::DelayLine;
using nr5g::test::ImpairmentConfig;
using nr5g::test::JitterDistribution;
using nr5g::test::LinkImpairment;
using nr5g::test::Verdict;

constexpr int64_t kMs = 1'000'000;

ImpairmentConfig five_g(uint64_t seed) {
  ImpairmentConfig c;
  c.delay_ns = 20 * kMs;
  c.jitter_ns = 10 * kMs;
  c.loss = 0.01;
  c.seed = seed;
  return c;
}

struct Stats {
  long n = 0, dropped = 0;
  double mean_ms = 0, std_ms = 0, min_ms = 1e300, max_ms = -1e300;
};

/// `n` packets 1 ms apart through `link`.
Stats run(LinkImpairment& link, long n) {
  Stats s;
  double sum = 0, sum2 = 0;
  for (long k = 0; k < n; ++k) {
    const Verdict v = link.on_packet(k * kMs);
    ++s.n;
    if (v.drop) {
      ++s.dropped;
      continue;
    }
    const double d = static_cast<double>(v.delay_ns) / kMs;
    sum += d;
    sum2 += d * d;
    s.min_ms = std::min(s.min_ms, d);
    s.max_ms = std::max(s.max_ms, d);
  }
  const double m = static_cast<double>(s.n - s.dropped);
  s.mean_ms = sum / m;
  s.std_ms = std::sqrt(std::max(0.0, sum2 / m - s.mean_ms * s.mean_ms));
  return s;
}

TEST(LinkImpairment, LossFractionIsWithinFourBinomialSigmas) {
  constexpr long kN = 200'000;
  for (const double p : {0.01, 0.2}) {
    for (const uint64_t seed : {1u, 2u, 77u}) {
      ImpairmentConfig c = five_g(seed);
      c.loss = p;
      LinkImpairment link(c);
      const Stats s = run(link, kN);
      const double expected = p * kN, sigma = std::sqrt(kN * p * (1 - p));  // 1 %: 2000 +- 44.5
      EXPECT_NEAR(static_cast<double>(s.dropped), expected, 4 * sigma) << "p " << p << " seed " << seed;
    }
  }
}

TEST(LinkImpairment, NoLossAndCertainLossAreExact) {
  ImpairmentConfig c = five_g(3);
  c.loss = 0.0;
  LinkImpairment none(c);
  EXPECT_EQ(run(none, 10'000).dropped, 0);
  c.loss = 1.0;
  LinkImpairment all(c);
  EXPECT_EQ(run(all, 10'000).dropped, 10'000);
}

TEST(LinkImpairment, UniformDelayFillsBasePlusMinusJitter) {
  constexpr long kN = 100'000;
  LinkImpairment link(five_g(5));
  const Stats s = run(link, kN);
  // Inside [10, 30] ms and reaching both ends (a draw within 0.1 ms of an
  // edge has probability 0.5 % each: missing it 99'000 times is impossible).
  EXPECT_GE(s.min_ms, 10.0);
  EXPECT_LE(s.max_ms, 30.0);
  EXPECT_LT(s.min_ms, 10.1);
  EXPECT_GT(s.max_ms, 29.9);
  // Uniform on [10, 30]: mean 20, std 10/sqrt(3) = 5.774 ms.
  const double sigma = 10.0 / std::sqrt(3.0);
  EXPECT_NEAR(s.mean_ms, 20.0, 4 * sigma / std::sqrt(static_cast<double>(kN)));  // +- 0.073 ms
  EXPECT_NEAR(s.std_ms, sigma, 0.02 * sigma);
}

TEST(LinkImpairment, UniformDelayIsFlatAcrossTheRange) {
  constexpr long kN = 100'000;
  LinkImpairment link(five_g(6));
  std::vector<long> bins(10, 0);
  long kept = 0;
  for (long k = 0; k < kN; ++k) {
    const Verdict v = link.on_packet(k * kMs);
    if (v.drop) continue;
    ++kept;
    const auto b = static_cast<std::size_t>(std::min<int64_t>(9, (v.delay_ns - 10 * kMs) / (2 * kMs)));
    ++bins[b];
  }
  const double expected = static_cast<double>(kept) / 10.0, sigma = std::sqrt(static_cast<double>(kept) * 0.1 * 0.9);
  for (std::size_t b = 0; b < bins.size(); ++b)
    EXPECT_NEAR(static_cast<double>(bins[b]), expected, 4 * sigma) << "bin " << b << " (2 ms wide from 10 ms)";
}

TEST(LinkImpairment, NormalDelayHasMeanBaseAndSigmaJitter) {
  constexpr long kN = 100'000;
  ImpairmentConfig c = five_g(7);
  c.delay_ns = 50 * kMs;  // 5 sigma above 0: the clamp at 0 does not bias the moments
  c.distribution = JitterDistribution::kNormal;
  LinkImpairment link(c);
  const Stats s = run(link, kN);
  const double n = static_cast<double>(s.n - s.dropped);
  EXPECT_NEAR(s.mean_ms, 50.0, 4 * 10.0 / std::sqrt(n));       // +- 0.13 ms
  EXPECT_NEAR(s.std_ms, 10.0, 4 * 10.0 / std::sqrt(2.0 * n));  // +- 0.09 ms
  // Unbounded, unlike the uniform: about 0.27 % of the draws lie beyond 3 sigma.
  EXPECT_LT(s.min_ms, 25.0);
  EXPECT_GT(s.max_ms, 75.0);
}

TEST(LinkImpairment, NormalDelayIsNeverNegative) {
  ImpairmentConfig c = five_g(8);
  c.delay_ns = 1 * kMs;
  c.distribution = JitterDistribution::kNormal;
  LinkImpairment link(c);
  const Stats s = run(link, 20'000);
  EXPECT_EQ(s.min_ms, 0.0) << "about half the draws are below 0 and clamped";
}

TEST(LinkImpairment, SameSeedSameFatesOtherSeedOtherFates) {
  LinkImpairment a(five_g(42)), b(five_g(42)), other(five_g(43));
  int differ = 0;
  for (long k = 0; k < 10'000; ++k) {
    const Verdict va = a.on_packet(k * kMs), vb = b.on_packet(k * kMs), vo = other.on_packet(k * kMs);
    ASSERT_EQ(va.drop, vb.drop) << "packet " << k;
    ASSERT_EQ(va.delay_ns, vb.delay_ns) << "packet " << k;
    ASSERT_EQ(va.deliver_at_ns, vb.deliver_at_ns) << "packet " << k;
    differ += va.drop != vo.drop || va.delay_ns != vo.delay_ns;
  }
  EXPECT_GT(differ, 9'000);
}

TEST(LinkImpairment, FateOfPacketKDependsOnlyOnSeedAndK) {
  // A FIFO link and a reordering one with the same seed draw the same
  // numbers: the same packets are dropped and get the same sampled delay.
  ImpairmentConfig fifo = five_g(9);
  fifo.reorder = false;
  LinkImpairment a(five_g(9)), b(fifo);
  for (long k = 0; k < 5'000; ++k) {
    const Verdict va = a.on_packet(k * kMs), vb = b.on_packet(k * kMs);
    ASSERT_EQ(va.drop, vb.drop);
    ASSERT_EQ(va.delay_ns, vb.delay_ns);
  }
}

TEST(LinkImpairment, JitterReordersUnlessFifo) {
  // Packets 1 ms apart with +-10 ms jitter: netem-like, many overtake the one
  // before; FIFO, none does, and each leaves no earlier than its own delay.
  for (const bool reorder : {true, false}) {
    ImpairmentConfig c = five_g(10);
    c.reorder = reorder;
    LinkImpairment link(c);
    int64_t last = INT64_MIN;
    long overtakes = 0, held = 0;
    for (long k = 0; k < 10'000; ++k) {
      const Verdict v = link.on_packet(k * kMs);
      if (v.drop) continue;
      EXPECT_GE(v.deliver_at_ns, k * kMs + v.delay_ns);
      if (reorder) {
        EXPECT_EQ(v.deliver_at_ns, k * kMs + v.delay_ns);
      }
      held += v.deliver_at_ns > k * kMs + v.delay_ns;
      overtakes += v.deliver_at_ns < last;
      last = std::max(last, v.deliver_at_ns);
    }
    if (reorder) {
      EXPECT_GT(overtakes, 1'000) << "netem-like: jitter 10x the spacing reorders";
    } else {
      EXPECT_EQ(overtakes, 0);
      EXPECT_GT(held, 1'000) << "FIFO: late packets hold up the next ones";
    }
  }
}

TEST(LinkImpairment, NoImpairmentDeliversAtOnce) {
  ImpairmentConfig c;
  LinkImpairment link(c);
  for (long k = 0; k < 1'000; ++k) {
    const Verdict v = link.on_packet(k * 7);
    ASSERT_FALSE(v.drop);
    ASSERT_EQ(v.deliver_at_ns, k * 7);
  }
}

TEST(LinkImpairment, ValidateRejectsNonsense) {
  EXPECT_EQ(nr5g::test::validate(five_g(1)), "");
  ImpairmentConfig c = five_g(1);
  c.loss = 1.5;
  EXPECT_NE(nr5g::test::validate(c), "");
  c = five_g(1);
  c.delay_ns = -1;
  EXPECT_NE(nr5g::test::validate(c), "");
  c = five_g(1);
  c.jitter_ns = -1;
  EXPECT_NE(nr5g::test::validate(c), "");
  JitterDistribution d{};
  EXPECT_TRUE(nr5g::test::parse_distribution("normal", d));
  EXPECT_EQ(d, JitterDistribution::kNormal);
  EXPECT_FALSE(nr5g::test::parse_distribution("pareto", d));
}

TEST(DelayLine, ReleasesInTimeOrderAndTiesInArrivalOrder) {
  DelayLine<std::string> line;
  line.push(30, "c");
  line.push(10, "a");
  line.push(20, "b1");
  line.push(20, "b2");
  line.push(20, "b3");
  EXPECT_EQ(line.next_ns(), 10);
  std::vector<std::pair<int64_t, std::string>> out;
  line.pop_due(9, out);
  EXPECT_TRUE(out.empty()) << "nothing before its time";
  line.pop_due(20, out);
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out[0].second, "a");
  EXPECT_EQ(out[1].second, "b1");
  EXPECT_EQ(out[2].second, "b2");
  EXPECT_EQ(out[3].second, "b3");
  EXPECT_EQ(line.size(), 1u);
  EXPECT_EQ(line.next_ns(), 30);
  line.pop_due(1000, out);
  EXPECT_EQ(out.back().second, "c");
  EXPECT_TRUE(line.empty());
}

}  // namespace
