#include "nr5g/dds/counters.hpp"

#include <algorithm>

namespace nr5g::dds {

namespace {
constexpr std::size_t kMaxLatencySamples = 20000;  // per status period

double percentile(std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}
}  // namespace

void EndpointCounters::add_latency_us(double us) {
  std::lock_guard<std::mutex> lock(latency_mutex_);
  if (latencies_us_.size() < kMaxLatencySamples) latencies_us_.push_back(us);
}

EndpointCounters::Snapshot EndpointCounters::snapshot(double period_s) {
  Snapshot s{};
  s.samples = samples.load();
  s.lost = lost.load();
  s.joined_late = joined_late.load();
  s.rejected = rejected.load();
  s.deadline_missed = deadline_missed.load();
  s.incompatible_qos = incompatible_qos.load();
  s.matched = matched.load();
  s.rate_hz = period_s > 0.0 ? static_cast<double>(s.samples - samples_at_last_snapshot_) / period_s
                             : 0.0;
  samples_at_last_snapshot_ = s.samples;
  std::vector<double> lat;
  {
    std::lock_guard<std::mutex> lock(latency_mutex_);
    lat.swap(latencies_us_);
  }
  if (!lat.empty()) {
    s.latency_max_us = *std::max_element(lat.begin(), lat.end());
    s.latency_p50_us = percentile(lat, 0.50);
    s.latency_p99_us = percentile(lat, 0.99);
  }
  return s;
}

}  // namespace nr5g::dds
