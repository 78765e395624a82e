// What the evaluator service saw of each topic (streams.json): sample count,
// stamp span and observed rate in scenario time, lost samples from
// header.seq gaps (seq is a per-writer counter), reordering, and for the
// pose topics the latency from the writer's DDS source timestamp to our
// callback and how many samples carried each PoseEstimate flag. add() and
// add_flags() are O(1) and allocation-free in steady state: they run in DDS
// callbacks of 200 Hz streams.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "nr5g/common/time.hpp"

namespace nr5g::eval {

/// The bits of PoseEstimate.flags (idl/nr5g_msg.idl, POSE_*; the evaluator
/// service checks at compile time that they match) with their streams.json
/// names. A new bit is one more row; unnamed bits are counted as "bit<k>".
struct PoseFlagBit {
  int bit;  // mask 1 << bit
  const char* name;
};
inline constexpr std::array<PoseFlagBit, 2> kPoseFlagBits{{{0, "no_radio"}, {1, "initialising"}}};

class StreamStats {
 public:
  /// `latency`: keep per-sample latencies (for p50/p99); `recorded_as`: the
  /// file the samples go to ("" for counted-only topics such as nr5g/imu);
  /// `pose_flags`: count PoseEstimate flags (add_flags) into streams.json.
  explicit StreamStats(bool latency = false, std::string recorded_as = "", bool pose_flags = false);

  /// One sample of writer `writer` (an opaque id, e.g. a hash of its DDS
  /// GUID): seq gaps and seq reordering are counted per writer, since
  /// header.seq is a per-writer counter (a second writer, or a restarted
  /// one, starts its own sequence). add() is add_from(0, ...).
  void add_from(uint64_t writer, uint64_t seq, time::Ns stamp_ns, time::Ns source_wall_ns, time::Ns receive_wall_ns);
  void add(uint64_t seq, time::Ns stamp_ns, time::Ns source_wall_ns, time::Ns receive_wall_ns) {
    add_from(0, seq, stamp_ns, source_wall_ns, receive_wall_ns);
  }
  /// Writers seen (distinct add_from ids).
  std::size_t writers() const { return last_seq_.size(); }
  /// Samples not recorded: from a writer that is not the stack's producer
  /// of the topic (not counted above either), or with a non-finite value
  /// (counted above: it came, in its writer's sequence); streams.json
  /// "refused_not_stack", "refused_non_finite".
  void refuse_not_stack() { ++refused_not_stack_; }
  void refuse_non_finite() { ++refused_non_finite_; }
  /// Counted above but not recorded: its stamp refused (stamp guard).
  void refuse_stamp() { ++refused_stamp_; }
  uint64_t refused_stamp() const { return refused_stamp_; }
  uint64_t refused_not_stack() const { return refused_not_stack_; }
  uint64_t refused_non_finite() const { return refused_non_finite_; }
  /// One sample's PoseEstimate.flags (call once per add() on pose topics).
  void add_flags(uint32_t flags);
  /// How far (scenario time) the sample's stamp was behind the newest IMU
  /// stamp received when it arrived: the radio pipeline's lag. In lockstep
  /// at most the lead (0.2 s) plus an epoch; a real-time run the machine
  /// cannot keep up with drifts to seconds, and the estimators then drop
  /// the fixes as too old (1.5 s).
  void add_behind_imu(double s);
  struct Behind {
    std::size_t samples = 0;
    double p50_s = 0, max_s = 0;
  };
  Behind behind_imu() const;

  uint64_t samples() const { return samples_; }
  /// Samples missing between consecutive seqs (seq jumps forward by > 1).
  uint64_t seq_gaps() const { return seq_gaps_; }
  /// seq not above the previous one (reordering, duplicate, writer restart).
  uint64_t seq_out_of_order() const { return seq_ooo_; }
  /// stamp not above the previous one (kept out of TUM files).
  uint64_t stamp_out_of_order() const { return stamp_ooo_; }
  time::Ns first_stamp_ns() const { return first_ns_; }
  time::Ns last_stamp_ns() const { return last_ns_; }
  /// (samples - 1) / (max stamp - min stamp), scenario time; 0 with < 2 samples.
  double rate_hz() const;

  struct Latency {
    std::size_t samples = 0;
    double p50_ms = 0, p99_ms = 0, max_ms = 0, mean_ms = 0;
  };
  /// Nearest-rank percentiles; samples == 0 when latency was not kept.
  Latency latency() const;
  bool keeps_latency() const { return latency_; }
  const std::string& recorded_as() const { return recorded_as_; }
  bool counts_flags() const { return pose_flags_; }
  /// Samples with any flag set; samples with bit k set.
  uint64_t flagged() const { return flagged_; }
  uint64_t flag_count(int bit) const { return bit >= 0 && bit < 32 ? flag_counts_[static_cast<std::size_t>(bit)] : 0; }

 private:
  bool latency_;
  std::string recorded_as_;
  bool pose_flags_;
  uint64_t flagged_ = 0;
  std::array<uint64_t, 32> flag_counts_{};
  uint64_t samples_ = 0, seq_gaps_ = 0, seq_ooo_ = 0, stamp_ooo_ = 0;
  uint64_t refused_not_stack_ = 0, refused_non_finite_ = 0, refused_stamp_ = 0;
  std::map<uint64_t, uint64_t> last_seq_;  ///< per writer: the newest seq seen
  time::Ns first_ns_ = 0, last_ns_ = 0, min_ns_ = 0, max_ns_ = 0;
  std::vector<float> latency_ms_;
  std::vector<float> behind_s_;
};

struct StreamsContext {
  std::string scenario, profile;
  double wall_duration_s = 0.0;  // from the first to the last recorded sample
  /// Samples DDS reported lost at the readers of the other processes
  /// (nr5g/status, latest report): process -> topic -> count, counts > 0 only.
  std::map<std::string, std::map<std::string, std::uint64_t>> dds_lost;
  /// Messages a stream reader missed because it matched its writer late
  /// (every process, this one included): process -> topic -> count.
  std::map<std::string, std::map<std::string, std::uint64_t>> dds_joined_late;
  /// Processes seen with more than one pid (restarted during the run).
  std::vector<std::string> restarted;
};

/// streams.json: {"schema", "scenario", "profile", "wall_duration_s",
/// "topics": {TOPIC: {...}}}; pose topics have "flags": {"any", NAME: count
/// per kPoseFlagBits row, "bit<k>" for other bits that occurred},
/// "dds_lost" and "dds_joined_late": {PROCESS: {TOPIC: count}}, "restarted":
/// [PROCESS]. Written through NAME.part; throws std::runtime_error.
std::string streams_json(const std::map<std::string, StreamStats>& topics, const StreamsContext& ctx);
void write_streams_json(const std::string& path, const std::map<std::string, StreamStats>& topics,
                        const StreamsContext& ctx);

}  // namespace nr5g::eval
