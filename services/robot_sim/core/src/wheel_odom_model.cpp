#include "nr5g/robot_sim/wheel_odom_model.hpp"

#include <cmath>

namespace nr5g::sim {

OdomSample ideal_odom(const TruthSample& truth, const WheelOdomConfig& cfg) {
  OdomSample s;
  s.stamp_ns = truth.stamp_ns;
  s.v_B = truth.q_BtoW.conjugate() * truth.v_BinW;
  s.w_B = truth.w_BinB;
  s.v_sigma_mps = cfg.v_sigma_mps;
  s.w_sigma_radps = cfg.w_sigma_radps;
  return s;
}

WheelOdomModel::WheelOdomModel(const WheelOdomConfig& cfg, uint64_t stream_seed) : cfg_(cfg), rng_(stream_seed) {
  phi_ = std::exp(-time::to_sec(cfg_.period_ns()) / cfg_.slip_scale_tau_s);
  if (cfg_.noise) {
    // Start from the stationary distribution of each OU process.
    slip_ = cfg_.slip_scale_mean + cfg_.slip_scale_sigma * normal_(rng_);
    yaw_ = cfg_.yaw_scale_sigma * normal_(rng_);
  }
}

OdomSample WheelOdomModel::measure(const TruthSample& truth) {
  OdomSample s = ideal_odom(truth, cfg_);
  if (!cfg_.noise) return s;
  const double wz = s.w_B.z();
  // Skid steer: the wheels slip more the harder the robot turns.
  s.v_B.x() *= 1.0 + slip_ - cfg_.turn_slip_per_radps * std::abs(wz);
  s.w_B.z() *= 1.0 + yaw_;
  for (int i = 0; i < 3; ++i) s.v_B[i] += cfg_.v_noise_mps * normal_(rng_);
  for (int i = 0; i < 3; ++i) s.w_B[i] += cfg_.w_noise_radps * normal_(rng_);
  // Exact OU discretisation over one period.
  const double q = std::sqrt(1.0 - phi_ * phi_);
  slip_ = cfg_.slip_scale_mean + phi_ * (slip_ - cfg_.slip_scale_mean) + cfg_.slip_scale_sigma * q * normal_(rng_);
  yaw_ = phi_ * yaw_ + cfg_.yaw_scale_sigma * q * normal_(rng_);
  return s;
}

}  // namespace nr5g::sim
