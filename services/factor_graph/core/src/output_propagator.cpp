#include "nr5g/factor_graph/output_propagator.hpp"

namespace nr5g::factor_graph {

void OutputPropagator::propagate(const nav::ImuSample& imu) {
  if (imu.stamp_ns <= stamp_ns_) return;
  const double dt = time::to_sec(imu.stamp_ns - stamp_ns_);
  nav::propagate(x_, &P_, imu_.f_B, imu_.w_B, imu.f_B, imu.w_B, dt, cfg_.imu,
                 dt > cfg_.max_imu_gap_s ? cfg_.gap_noise_scale : 1.0);
  stamp_ns_ = imu.stamp_ns;
  imu_ = imu;
}

void OutputPropagator::reset(time::Ns t, const nav::NavState& x, const nav::Mat15& P, const ImuBuffer& imu) {
  x_ = x;
  P_ = P;
  stamp_ns_ = t;
  imu_ = imu.at(t);
  for (const nav::ImuSample& s : imu) propagate(s);  // the buffered samples after t
}

PoseWithCov OutputPropagator::pose() const {
  PoseWithCov out = nav::make_pose(stamp_ns_, x_, P_, imu_);
  out.valid = true;
  out.coasting = last_radio_ns_ < 0 || time::to_sec(stamp_ns_ - last_radio_ns_) > cfg_.coast_after_s;
  return out;
}

}  // namespace nr5g::factor_graph
