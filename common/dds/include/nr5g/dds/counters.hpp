// Per-endpoint health counters, filled by DDS listeners and by the service
// (rejects), read by the status publisher once per second.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

namespace nr5g::dds {

class EndpointCounters {
 public:
  EndpointCounters(std::string topic, bool is_writer) : topic_(std::move(topic)), is_writer_(is_writer) {}

  const std::string& topic() const { return topic_; }
  bool is_writer() const { return is_writer_; }

  std::atomic<uint64_t> samples{0};
  std::atomic<uint64_t> lost{0};
  /// Stream readers: messages a writer had sent before this reader matched
  /// it (the header.seq of the first message received from each writer).
  std::atomic<uint64_t> joined_late{0};
  std::atomic<uint64_t> rejected{0};
  std::atomic<uint64_t> deadline_missed{0};
  std::atomic<uint64_t> incompatible_qos{0};
  std::atomic<int32_t> matched{0};

  /// Records one delivery latency (source timestamp to reception), in us.
  void add_latency_us(double us);

  struct Snapshot {
    uint64_t samples, lost, joined_late, rejected, deadline_missed, incompatible_qos;
    int32_t matched;
    double rate_hz, latency_p50_us, latency_p99_us, latency_max_us;
  };
  /// Rate since the previous snapshot over `period_s`; latency percentiles
  /// over the samples since the previous snapshot (cleared after).
  Snapshot snapshot(double period_s);

 private:
  std::string topic_;
  bool is_writer_;
  std::mutex latency_mutex_;
  std::vector<double> latencies_us_;
  uint64_t samples_at_last_snapshot_ = 0;
};

}  // namespace nr5g::dds
