#include "link_impairment.hpp"

#include <algorithm>
#include <cmath>

namespace nr5g::test {

std::string validate(const ImpairmentConfig& c) {
  if (c.delay_ns < 0) return "delay must be >= 0";
  if (c.jitter_ns < 0) return "jitter must be >= 0";
  if (!(c.loss >= 0.0 && c.loss <= 1.0)) return "loss must be in [0, 1]";
  return "";
}

bool parse_distribution(const std::string& s, JitterDistribution& d) {
  if (s == "uniform")
    d = JitterDistribution::kUniform;
  else if (s == "normal")
    d = JitterDistribution::kNormal;
  else
    return false;
  return true;
}

LinkImpairment::LinkImpairment(const ImpairmentConfig& c) : config_(c), rng_(c.seed) {}

double LinkImpairment::uniform01() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }

Verdict LinkImpairment::on_packet(int64_t now_ns) {
  // Always three draws, in this order, so packet k's fate depends on the
  // seed and k only (not on what happened to the packets before it).
  const double u_loss = uniform01();
  const double u_delay = uniform01();
  const double u_angle = uniform01();  // normal only: the Box-Muller angle
  Verdict v;
  if (u_loss < config_.loss) {
    v.drop = true;
    return v;
  }
  const double base = static_cast<double>(config_.delay_ns), jitter = static_cast<double>(config_.jitter_ns);
  double delay = base;
  if (config_.jitter_ns > 0) {
    if (config_.distribution == JitterDistribution::kUniform) {
      delay = base + jitter * (2.0 * u_delay - 1.0);
    } else {
      // Box-Muller (netem uses a table of the inverse CDF instead): one
      // standard normal from two uniforms; u_delay in [0, 1), so 1 - u_delay
      // is never 0 and the log is finite.
      const double r = std::sqrt(-2.0 * std::log1p(-u_delay));
      delay = base + jitter * r * std::cos(2.0 * M_PI * u_angle);
    }
  }
  v.delay_ns = std::max<int64_t>(0, std::llround(delay));
  v.deliver_at_ns = now_ns + v.delay_ns;
  if (!config_.reorder) v.deliver_at_ns = std::max(v.deliver_at_ns, last_deliver_at_ns_);
  last_deliver_at_ns_ = v.deliver_at_ns;
  return v;
}

}  // namespace nr5g::test
