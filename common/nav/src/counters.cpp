#include "nr5g/nav/counters.hpp"

namespace nr5g::nav {

const char* to_string(Stream s) {
  switch (s) {
    case Stream::Imu:
      return "imu";
    case Stream::Fix:
      return "fix";
    case Stream::Odom:
      return "odom";
    case Stream::Range:
      return "range";
    case Stream::RssiPose:
      return "rssi_pose";
    case Stream::Gravity:
      return "gravity";
    case Stream::kCount:
      break;
  }
  return "?";
}

const char* to_string(Reason r) {
  switch (r) {
    case Reason::NonFinite:
      return "non_finite";
    case Reason::OutOfOrder:
      return "out_of_order";
    case Reason::ImuGap:
      return "imu_gap";
    case Reason::BadCovariance:
      return "bad_covariance";
    case Reason::Gated:
      return "gated";
    case Reason::NotInitialised:
      return "not_initialised";
    case Reason::TooFewRanges:
      return "too_few_ranges";
    case Reason::TooOld:
      return "too_old";
    case Reason::Dynamic:
      return "dynamic";
    case Reason::ForcedReset:
      return "forced_reset";
    case Reason::kCount:
      break;
  }
  return "?";
}

std::string Counters::summary() const {
  std::string out;
  for (std::size_t s = 0; s < accepted.size(); ++s) {
    std::string part;
    if (accepted[s] != 0) part += " accepted " + std::to_string(accepted[s]);
    for (std::size_t r = 0; r < events[s].size(); ++r)
      if (events[s][r] != 0)
        part += std::string(part.empty() ? " " : ", ") + to_string(static_cast<Reason>(r)) + " " +
                std::to_string(events[s][r]);
    if (part.empty()) continue;
    if (!out.empty()) out += "; ";
    out += std::string(to_string(static_cast<Stream>(s))) + ":" + part;
  }
  return out;
}

}  // namespace nr5g::nav
