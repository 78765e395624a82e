// Bounded stamps: one input gate for every stream a process reads
// (docs/topics.md, "Stamp rules"). A sample is accepted only if its stamp
// is in scenario time (>= 0), after the stream's last accepted stamp, and
// not further ahead than max_lead of a reference: the later of the
// stream's own last accepted stamp and the process's scenario clock.
//
// The scenario clock is what the process's inputs agree on, never what
// arrived first: it starts at 0 (every scenario starts there) and moves to
// the latest time that `quorum` streams have reached (with fewer streams
// than that, the latest time all of them have reached). One stream alone
// cannot move another stream's bound.
//
// A genuine jump of a stream's time (a source restarted later, a long
// stall, a process that joins a running stack) is recovered: `confirm`
// consecutive samples beyond the bound, increasing and each within max_lead
// of the one before, re-base the stream on the last of them, provided
// another stream has been seen near the new time too (or the process has
// only this one stream). So one sample, or one burst of one stream, can
// never move or disable a stream; the rejected ones are counted by reason.
//
// No DDS, no wall clock: the shells call admit() in their reader callbacks
// (under the participant's callback mutex), before any hold queue.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "nr5g/common/time.hpp"

namespace nr5g::time {

enum class StampVerdict : uint8_t {
  Accepted,     ///< in order and within the bound
  Rebased,      ///< accepted: it confirmed a jump of the stream's time base
  BeforeStart,  ///< stamp < 0: not scenario time
  Duplicate,    ///< the stream's last accepted stamp again
  OutOfOrder,   ///< earlier than the stream's last accepted stamp
  Future,       ///< further ahead than max_lead of the stream's reference
  kCount
};

/// Accepted or Rebased.
constexpr bool accepted(StampVerdict v) { return v == StampVerdict::Accepted || v == StampVerdict::Rebased; }
/// "accepted", "stamp_rebased", "stamp_before_start", "stamp_duplicate",
/// "stamp_out_of_order", "stamp_future" (the reason names in nr5g/status).
const char* to_string(StampVerdict v);

struct StampGuardConfig {
  /// How far a stamp may be ahead of the later of the stream's last
  /// accepted stamp and the scenario clock.
  Ns max_lead_ns = 2 * kNsPerSec;
  /// Consecutive consistent samples beyond the bound that re-base a stream (>= 2).
  int confirm = 3;
  /// Streams that must have reached a time for the scenario clock to be there (>= 1).
  std::size_t quorum = 2;
};

class StampGuard {
 public:
  using StreamId = std::size_t;

  /// Throws std::invalid_argument for max_lead_ns <= 0, confirm < 2 or quorum < 1.
  explicit StampGuard(StampGuardConfig cfg = {});

  /// The stream called `name` (registered on first use).
  StreamId stream(const std::string& name);
  /// The verdict on a sample of stream `s` stamped `t`; an accepted stamp
  /// becomes the stream's last and may move the scenario clock.
  StampVerdict admit(StreamId s, Ns t);

  /// The scenario clock (0 until the inputs agree on a later time).
  Ns clock() const { return clock_; }
  /// The stream's last accepted stamp (-1: none yet).
  Ns last(StreamId s) const { return streams_.at(s).have ? streams_.at(s).last : -1; }
  /// The latest stamp stream `s` may have now (its reference + max_lead).
  Ns bound(StreamId s) const;
  uint64_t count(StreamId s, StampVerdict v) const { return streams_.at(s).counts[static_cast<std::size_t>(v)]; }
  const std::string& name(StreamId s) const { return streams_.at(s).name; }
  std::size_t streams() const { return streams_.size(); }
  const StampGuardConfig& config() const { return cfg_; }

 private:
  struct Stream {
    std::string name;
    bool have = false;
    Ns last = 0;
    int run = 0;      ///< consecutive samples beyond the bound, consistent with each other
    Ns run_last = 0;  ///< the latest of them
    std::array<uint64_t, static_cast<std::size_t>(StampVerdict::kCount)> counts{};
  };
  StampVerdict verdict(Stream& st, StreamId s, Ns t);
  /// Another stream has accepted, or has tried, a stamp within max_lead of t.
  bool seconded(StreamId s, Ns t) const;
  void update_clock();

  StampGuardConfig cfg_;
  std::vector<Stream> streams_;
  Ns clock_ = 0;
};

}  // namespace nr5g::time
