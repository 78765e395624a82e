#include "nr5g/dds/input_guard.hpp"

namespace nr5g::dds {

bool InputGuard::admit(time::StampGuard::StreamId s, time::Ns t, EndpointCounters* counters) {
  const time::Ns bound = guard_.bound(s);
  const time::Ns last = guard_.last(s);
  const time::StampVerdict v = guard_.admit(s, t);
  if (v == time::StampVerdict::Accepted) return true;
  const bool ok = time::accepted(v);
  if (counters) counters->count_reason(time::to_string(v), 1, !ok);
  uint64_t suppressed = 0;
  if (v == time::StampVerdict::Rebased) {
    spdlog::warn("{}: time base moved from {:.3f} s to {:.3f} s ({} consistent samples beyond the bound)",
                 guard_.name(s), time::to_sec(last), time::to_sec(t), guard_.config().confirm);
  } else if (log_.allow(suppressed)) {
    spdlog::warn(
        "{}: refused a sample stamped {:.6f} s: {} (last accepted {:.6f} s, bound {:.6f} s; {} similar "
        "suppressed)",
        guard_.name(s), time::to_sec(t), time::to_string(v), time::to_sec(last), time::to_sec(bound), suppressed);
  }
  return ok;
}

std::string InputGuard::summary() const {
  std::string out;
  for (std::size_t s = 0; s < guard_.streams(); ++s) {
    std::string part;
    for (std::size_t v = 1; v < static_cast<std::size_t>(time::StampVerdict::kCount); ++v)
      if (const uint64_t n = guard_.count(s, static_cast<time::StampVerdict>(v)))
        part += std::string(part.empty() ? " " : ", ") + time::to_string(static_cast<time::StampVerdict>(v)) + " " +
                std::to_string(n);
    if (!part.empty()) out += (out.empty() ? "" : "; ") + guard_.name(s) + ":" + part;
  }
  return out.empty() ? "none" : out;
}

}  // namespace nr5g::dds
