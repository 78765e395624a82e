// Flow control of the lockstep experiment mode (docs/running.md, "Lockstep").
//
// The source of the world (robot_sim) releases a sample stamped t only when
// every process of the stack has got to t - lead in scenario time (each one
// reports how far it has got on nr5g/progress). So no process is ever more
// than `lead` behind the source, the reliable queues between them never hold
// more than `lead` of data, and nothing is dropped because a consumer is
// busy: a slow or loaded machine runs the same experiment, only slower.
//
// Every process repeats its progress at least every 0.5 s of wall time (the
// heartbeat of StatusPublisher), moving or not. A process not heard for
// `stall` of wall time while it holds the gate is taken as gone (killed,
// stopped, cut off) and is not waited for until it reports again; the stall
// is counted and reported. A process that is heard is waited for however
// long it takes: a busy or starved one is slow, not gone, and skipping it
// would overflow its queues. A process that reports "ready"
// (stamp -1) after it had got further (a restart) has missed the data in
// between anyway: it is not waited for until it has caught up to within the
// lead of the source. Pure logic, no DDS, no threads:
// the caller feeds reports and asks, with the wall time of its choice.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "nr5g/common/time.hpp"

namespace nr5g::time {

class ProgressGate {
 public:
  /// `processes`: the names to wait for (empty: the gate is always open).
  /// `lead`: how far (scenario time) the source may run ahead of the slowest.
  /// `stall`: wall time after which a process not heard is taken as gone.
  ProgressGate(std::vector<std::string> processes, Ns lead, Ns stall);

  /// A progress report: `process` has handled its input up to scenario time `t`.
  /// Reports from processes not in the list are ignored; returns whether it was used.
  /// `inputs`: the topics it reads (its nr5g/progress says), kept for
  /// readers_of(); `matched`: per input, the writers its reader has matched.
  bool report(const std::string& process, Ns t, Ns wall_now, std::vector<std::string> inputs = {},
              std::vector<uint32_t> matched = {});
  /// True when the sample stamped `t` may be released at wall time `wall_now`.
  /// Marks processes as stalled (see above) as a side effect.
  bool open(Ns t, Ns wall_now);
  /// Every listed process has reported at least once.
  bool all_reported() const;
  /// How many listed processes read `topic` (their latest report's inputs):
  /// the readers a writer of it must have matched before its first sample.
  std::size_t readers_of(const std::string& topic) const;
  /// The listed processes that read `topic` but whose reader has not yet
  /// matched a writer of it (comma-separated; empty: none). A writer that
  /// has matched a reader is not yet a writer that reader has matched: a
  /// sample sent in between is dropped by the reader (across hosts, with
  /// a lost discovery packet, for a second or more).
  std::string not_matching(const std::string& topic) const;

  /// The process holding the gate at `t` (empty if open), for logs.
  std::string holder(Ns t) const;
  /// Wall time since `process`'s progress last moved (0 if unknown), for logs.
  Ns unmoved_for(const std::string& process, Ns wall_now) const;
  /// Names that have not reported yet, comma-separated (for the start-up error).
  std::string missing() const;
  /// The slowest reported progress (INT64_MAX if none are listed).
  Ns slowest() const;
  uint64_t stalls() const { return stalls_; }
  uint64_t rejoins() const { return rejoins_; }
  /// Per process: how many times it was taken as gone.
  std::string stall_summary() const;
  /// Every process's latest progress (s; "gone"/"rejoining" marked), for logs.
  std::string progress_summary() const;
  Ns lead() const { return lead_; }
  bool enabled() const { return !procs_.empty(); }

 private:
  struct Proc {
    bool reported = false;
    Ns t = -1;               ///< latest reported scenario time
    Ns moved_wall = 0;       ///< wall time of the last change of t
    Ns heard_wall = 0;       ///< wall time of the last report
    bool idle = false;       ///< not heard for the stall: not waited for until it reports again
    bool rejoining = false;  ///< restarted: not waited for until it has caught up
    uint64_t stalls = 0;
    std::vector<std::string> inputs;
    std::vector<uint32_t> matched;  ///< per input (empty: not reported)
  };
  bool holds(const Proc& p, Ns t) const { return !p.idle && !p.rejoining && p.t < t - lead_; }
  std::map<std::string, Proc> procs_;
  Ns lead_;
  Ns stall_;
  uint64_t stalls_ = 0;
  uint64_t rejoins_ = 0;
};

}  // namespace nr5g::time
