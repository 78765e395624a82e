// An estimator's input counters (nav::Counters) as nr5g/status reasons: the
// non-zero events of one stream by reason name ("non_finite", "gated",
// "too_old", ...), for EndpointCounters::set_reason.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "nr5g/nav/counters.hpp"

namespace nr5g::nav_msg {

/// `prefix` goes before each reason name (e.g. "gravity_" for the IMU's gravity updates).
inline std::vector<std::pair<std::string, uint64_t>> reasons(const nav::Counters& c, nav::Stream s,
                                                             const std::string& prefix = "") {
  std::vector<std::pair<std::string, uint64_t>> out;
  for (std::size_t r = 0; r < static_cast<std::size_t>(nav::Reason::kCount); ++r)
    if (const uint64_t n = c.get(s, static_cast<nav::Reason>(r)))
      out.emplace_back(prefix + nav::to_string(static_cast<nav::Reason>(r)), n);
  return out;
}

}  // namespace nr5g::nav_msg
