// Per-endpoint health counters, filled by DDS listeners and by the service
// (rejects), read by the status publisher once per second.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <map>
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
  /// Writers: messages written so far (the next header.seq).
  std::atomic<uint32_t> next_seq{0};
  /// Readers of a stream: the next header.seq of each writer (by its 16-byte
  /// GUID) is recorded, so received_from() can say how far this reader has
  /// got with a producer (WatermarkFollower). Set by Participant::reader().
  bool tracks_writers = false;
  /// False once the reader is destroyed (its counters live on for the status).
  std::atomic<bool> live{true};
  /// A message with header.seq `seq` from writer `guid`; returns true if
  /// it is the first one from that writer.
  bool note_writer(const std::array<uint8_t, 16>& guid, uint32_t seq);
  /// The next header.seq received from the writer(s) of the participant
  /// with GUID prefix `prefix` (0 if none yet).
  uint32_t received_from(const std::array<uint8_t, 12>& prefix) const;

  /// Samples refused for `reason` (a stamp_guard reason, "cell_moved", ...):
  /// counted by reason and, with `reject`, in `rejected` too.
  void count_reason(const std::string& reason, uint64_t n = 1, bool reject = true);
  /// Sets a reason's count to `total` (an estimator's own input counters,
  /// copied in before each status sample; not added to `rejected`).
  void set_reason(const std::string& reason, uint64_t total);
  /// Every reason with a non-zero count, by name.
  std::map<std::string, uint64_t> reasons() const;

  /// Records one delivery latency (source timestamp to reception), in us.
  void add_latency_us(double us);

  struct Snapshot {
    uint64_t samples, lost, joined_late, rejected, deadline_missed, incompatible_qos;
    int32_t matched;
    double rate_hz, latency_p50_us, latency_p99_us, latency_max_us;
    std::map<std::string, uint64_t> reasons;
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
  mutable std::mutex reasons_mutex_;
  std::map<std::string, uint64_t> counted_, set_;
  mutable std::mutex writers_mutex_;
  std::map<std::array<uint8_t, 16>, uint32_t> writer_next_;
};

}  // namespace nr5g::dds
