#include "nr5g/nav/validate.hpp"

#include <cmath>

#include <Eigen/Cholesky>

namespace nr5g::nav {

bool spd(const Eigen::MatrixXd& C) {
  if (!C.allFinite()) return false;
  if ((C - C.transpose()).cwiseAbs().maxCoeff() > 1e-9 * (1.0 + C.cwiseAbs().maxCoeff())) return false;
  return Eigen::LLT<Eigen::MatrixXd>(C).info() == Eigen::Success;
}

std::optional<Reason> invalid(const ImuSample& imu) {
  if (!imu.f_B.allFinite() || !imu.w_B.allFinite()) return Reason::NonFinite;
  return std::nullopt;
}

std::optional<Reason> invalid(const OdomSample& odom) {
  if (!odom.v_B.allFinite() || !odom.w_B.allFinite() || !std::isfinite(odom.v_sigma_mps)) return Reason::NonFinite;
  if (odom.v_sigma_mps <= 0.0) return Reason::BadCovariance;
  return std::nullopt;
}

std::optional<Reason> invalid(const PositionFix& fix, bool planar) {
  const int m = planar ? 2 : 3;
  if (!fix.p_inW.head(m).allFinite() || !fix.cov.topLeftCorner(m, m).allFinite()) return Reason::NonFinite;
  if (!spd(fix.cov.topLeftCorner(m, m))) return Reason::BadCovariance;
  return std::nullopt;
}

std::optional<Reason> invalid(const RangeMeasurement& range) {
  if (!range.p_GinW.allFinite() || !std::isfinite(range.range_m) || !std::isfinite(range.sigma_m))
    return Reason::NonFinite;
  if (range.sigma_m <= 0.0) return Reason::BadCovariance;
  return std::nullopt;
}

}  // namespace nr5g::nav
