// The stamp guard (common/core stamp_guard.hpp) at a process's DDS inputs:
// each refused sample is counted in its reader's nr5g/status by reason
// (TopicStatus.reasons: stamp_future, stamp_out_of_order, ...) and logged,
// rate-limited, with the stream, the stamp and the bound. A re-based stream
// is logged and counted (stamp_rebased) but not refused. Use it under the
// participant's callback mutex (every reader callback is).
#pragma once

#include <string>

#include "nr5g/common/log.hpp"
#include "nr5g/common/stamp_guard.hpp"
#include "nr5g/dds/counters.hpp"

namespace nr5g::dds {

class InputGuard {
 public:
  explicit InputGuard(time::StampGuardConfig cfg = {}) : guard_(cfg) {}

  time::StampGuard::StreamId stream(const std::string& name) { return guard_.stream(name); }
  /// True when the sample is to be used; otherwise counted on `counters`
  /// (if given) and logged.
  bool admit(time::StampGuard::StreamId s, time::Ns t, EndpointCounters* counters);
  const time::StampGuard& guard() const { return guard_; }
  /// "imu: stamp_future 1, ...; prs/3: ..." (non-zero refusals only; "none").
  std::string summary() const;

 private:
  time::StampGuard guard_;
  log::RateLimiter log_;
};

/// A cell announcement through a radio::CellGuard (header-only, so this
/// layer does not link the radio library): true when it is taken; a
/// refused one (a known gNB moved without a higher version, a non-finite
/// position) is counted on `counters` by reason and logged with the gNB and
/// the distance; a move by version is logged and counted, not refused.
template <class CellGuard, class Vector>
bool admit_cell(CellGuard& guard, uint32_t gnb_id, const Vector& p_GinW, uint32_t version, EndpointCounters* counters) {
  const auto c = guard.check(gnb_id, p_GinW, version);
  const bool ok = taken(c.verdict);
  if (c.verdict == decltype(c.verdict)::New || c.verdict == decltype(c.verdict)::Repeat) return true;
  if (counters) counters->count_reason(to_string(c.verdict), 1, !ok);
  if (ok)
    spdlog::warn("nr5g/cell_info: gNB {} moved by {:.3f} m with version {} (was {}): taken", gnb_id, c.moved_m, version,
                 c.known_version);
  else
    spdlog::error(
        "nr5g/cell_info: REFUSED gNB {}: {} by {:.3f} m with version {} (known version {}): a known gNB "
        "moves only with a higher version",
        gnb_id, to_string(c.verdict), c.moved_m, version, c.known_version);
  return ok;
}

}  // namespace nr5g::dds
