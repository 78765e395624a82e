// Exact watermarks across DDS writers (docs/running.md, "Lockstep").
//
// A process's nr5g/progress says "I have handled my input up to t", and a
// consumer that holds its own input until a producer has got to t (the
// HoldQueues of pose_fusion, factor_graph, rem_mapper; ue_receiver closing
// its epochs) needs every output the producer wrote before that report. DDS
// orders samples per writer only: the progress report and the outputs come
// from different writers and may arrive in either order, on one host under
// load and across hosts always. So each report also lists, per output topic,
// how many messages the producer had written by then (`next_seq`: the next
// header.seq of that writer), and the consumer applies the report only once
// it has received that far on every one of those topics that it reads.
//
// Pure logic, no DDS: the caller says what it has received.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "nr5g/common/time.hpp"

namespace nr5g::time {

/// A producer had written messages 0 .. next_seq-1 on `topic`.
struct Written {
  std::string topic;
  uint32_t next_seq = 0;
};

class WatermarkFollower {
 public:
  /// A progress report of the producer: it had got to `t` and written `written`.
  void report(Ns t, std::vector<Written> written) {
    pending_.push_back({t, std::move(written)});
    if (pending_.size() > kMaxPending) pending_.pop_front();  // a newer report supersedes it
  }
  /// The producer restarted (a new writer: its sequences start again).
  void reset() { pending_.clear(); }

  /// The newest report whose every promise is met, if any, and forgets it
  /// and all older ones. `received(topic)` is the number of messages (next
  /// header.seq) received from the producer on `topic`, or std::nullopt if
  /// this process does not read it (no wait for it).
  /// Reports come in write order and a producer's counts only grow, so
  /// the met ones are the oldest: the scan stops at the first unmet one
  /// (this runs after every stream sample, while a report waits).
  template <class Received>
  std::optional<Ns> advance(Received&& received) {
    std::optional<Ns> out;
    while (!pending_.empty() && is_met(pending_.front(), received)) {
      out = pending_.front().t;
      pending_.pop_front();
    }
    return out;
  }
  /// Reports received but not yet applied.
  std::size_t waiting() const { return pending_.size(); }
  /// The oldest report not yet applied (for logs; INT64_MIN if none).
  Ns oldest_waiting() const { return pending_.empty() ? INT64_MIN : pending_.front().t; }

 private:
  // Counts only grow, so the newest reports say everything older ones do:
  // beyond this many unmet ones, the oldest are dropped.
  static constexpr std::size_t kMaxPending = 4096;
  struct Report {
    Ns t;
    std::vector<Written> written;
  };
  template <class Received>
  static bool is_met(const Report& r, Received& received) {
    for (const auto& w : r.written) {
      const std::optional<uint32_t> got = received(w.topic);
      if (got && *got < w.next_seq) return false;
    }
    return true;
  }
  std::deque<Report> pending_;
};

}  // namespace nr5g::time
