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
std::array<uint8_t, 16> guid_floor(const std::array<uint8_t, 12>& prefix) {
  std::array<uint8_t, 16> g{};
  std::copy(prefix.begin(), prefix.end(), g.begin());
  return g;
}
}  // namespace

bool EndpointCounters::note_writer(const std::array<uint8_t, 16>& guid, uint32_t seq) {
  std::lock_guard<std::mutex> lock(writers_mutex_);
  auto [it, first] = writer_next_.try_emplace(guid, seq + 1);
  if (!first) it->second = std::max(it->second, seq + 1);
  return first;
}

uint32_t EndpointCounters::received_from(const std::array<uint8_t, 12>& prefix) const {
  std::lock_guard<std::mutex> lock(writers_mutex_);
  uint32_t n = 0;
  for (auto it = writer_next_.lower_bound(guid_floor(prefix)); it != writer_next_.end(); ++it) {
    if (!std::equal(prefix.begin(), prefix.end(), it->first.begin())) break;
    n = std::max(n, it->second);
  }
  return n;
}

void EndpointCounters::count_reason(const std::string& reason, uint64_t n, bool reject) {
  {
    std::lock_guard<std::mutex> lock(reasons_mutex_);
    counted_[reason] += n;
  }
  if (reject) rejected.fetch_add(n, std::memory_order_relaxed);
}

void EndpointCounters::set_reason(const std::string& reason, uint64_t total) {
  std::lock_guard<std::mutex> lock(reasons_mutex_);
  set_[reason] = total;
}

std::map<std::string, uint64_t> EndpointCounters::reasons() const {
  std::lock_guard<std::mutex> lock(reasons_mutex_);
  std::map<std::string, uint64_t> all = counted_;
  for (const auto& [r, n] : set_) all[r] += n;
  for (auto it = all.begin(); it != all.end();) it = it->second == 0 ? all.erase(it) : std::next(it);
  return all;
}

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
  s.reasons = reasons();
  s.rate_hz = period_s > 0.0 ? static_cast<double>(s.samples - samples_at_last_snapshot_) / period_s : 0.0;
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
