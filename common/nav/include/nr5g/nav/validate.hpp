// One input validation for every estimator (the EKF, its replay, the
// smoother): whether a sample is usable on its own merits, and the stamp
// order of a stream. The callers count the reason (counters.hpp) and drop
// the sample; nothing an input can contain reaches the maths.
#pragma once

#include <optional>

#include <Eigen/Core>

#include "nr5g/common/time.hpp"
#include "nr5g/nav/counters.hpp"
#include "nr5g/nav/measurements.hpp"
#include "nr5g/nav/samples.hpp"

namespace nr5g::nav {

/// Symmetric (to 1e-9 relative) and positive definite (Cholesky succeeds).
bool spd(const Eigen::MatrixXd& C);

/// Why a sample cannot be used (NonFinite: a NaN/Inf value, covariance or
/// sigma; BadCovariance: a covariance that is not SPD or a sigma <= 0), or
/// nullopt when it can.
std::optional<Reason> invalid(const ImuSample& imu);
std::optional<Reason> invalid(const OdomSample& odom);
/// `planar`: only x, y (and their 2x2 covariance) are measured.
std::optional<Reason> invalid(const PositionFix& fix, bool planar);
std::optional<Reason> invalid(const RangeMeasurement& range);

/// The stamp order of one stream: a sample must be newer than the last one
/// admitted (else OutOfOrder: late, duplicated or replayed).
class StampOrder {
 public:
  /// `t` is newer than the last admitted stamp (or none was admitted yet).
  bool newer(time::Ns t) const { return !have_ || t > last_; }
  /// True, and remembered, when `t` is newer.
  bool admit(time::Ns t) {
    if (!newer(t)) return false;
    have_ = true;
    last_ = t;
    return true;
  }
  time::Ns last() const { return last_; }

 private:
  bool have_ = false;
  time::Ns last_ = 0;
};

}  // namespace nr5g::nav
