// Input-validation and gating counters with reason enums, shared by the EKF
// and the smoother. Nothing an input can contain crashes an estimator: it is
// dropped (or handled) and counted here.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace nr5g::nav {

enum class Stream : uint8_t { Imu, Fix, Odom, Range, RssiPose, Gravity, kCount };

enum class Reason : uint8_t {
  NonFinite,       ///< NaN/Inf in a value, a covariance or a sigma
  OutOfOrder,      ///< stamp not after the previous one of the same stream
  ImuGap,          ///< IMU gap over max_imu_gap_s: handled (see docs), counted
  BadCovariance,   ///< not symmetric positive definite, or a sigma <= 0
  Gated,           ///< Mahalanobis chi^2 gate
  NotInitialised,  ///< arrived before the estimator could use it
  TooFewRanges,    ///< range epoch with fewer usable ranges than needed
  TooOld,          ///< older than the estimator's latency tolerance
  Dynamic,         ///< gravity update skipped: |f| too far from g or rotating
  ForcedReset,     ///< consecutive gated fixes that agree: the state was re-initialised from them
  kCount
};

const char* to_string(Stream s);
const char* to_string(Reason r);

struct Counters {
  std::array<uint64_t, static_cast<std::size_t>(Stream::kCount)> accepted{};
  std::array<std::array<uint64_t, static_cast<std::size_t>(Reason::kCount)>, static_cast<std::size_t>(Stream::kCount)>
      events{};

  void accept(Stream s) { ++accepted[static_cast<std::size_t>(s)]; }
  void count(Stream s, Reason r) { ++events[static_cast<std::size_t>(s)][static_cast<std::size_t>(r)]; }
  uint64_t get(Stream s, Reason r) const { return events[static_cast<std::size_t>(s)][static_cast<std::size_t>(r)]; }
  uint64_t accepted_of(Stream s) const { return accepted[static_cast<std::size_t>(s)]; }
  /// Adds o's counts to these.
  void merge(const Counters& o) {
    for (std::size_t s = 0; s < accepted.size(); ++s) {
      accepted[s] += o.accepted[s];
      for (std::size_t r = 0; r < events[s].size(); ++r) events[s][r] += o.events[s][r];
    }
  }
  bool operator==(const Counters& o) const { return accepted == o.accepted && events == o.events; }
  /// "imu: accepted 1000, non_finite 2; fix: ..." (non-zero entries only).
  std::string summary() const;
};

}  // namespace nr5g::nav
