#include "nr5g/robot_sim/imu_model.hpp"

namespace nr5g::sim {

ImuSample ideal_imu(const TruthSample& truth) {
  ImuSample s;
  s.stamp_ns = truth.stamp_ns;
  // Paper Eq. 6: the accelerometer measures a - g in the body frame.
  s.f_B = truth.q_BtoW.conjugate() * (truth.a_BinW - gravity_W());
  s.w_B = truth.w_BinB;
  return s;
}

ImuModel::ImuModel(const ImuConfig& cfg, uint64_t stream_seed) : cfg_(cfg), rng_(stream_seed) {
  if (cfg_.noise) {
    b_a_ = cfg_.accelerometer_bias_sigma0 * gauss3();
    b_g_ = cfg_.gyroscope_bias_sigma0 * gauss3();
  }
}

Eigen::Vector3d ImuModel::gauss3() {
  // Sequenced draws: x, y, z (argument evaluation order is unspecified).
  const double x = normal_(rng_);
  const double y = normal_(rng_);
  const double z = normal_(rng_);
  return {x, y, z};
}

ImuSample ImuModel::measure(const TruthSample& truth) {
  ImuSample s = ideal_imu(truth);
  if (!cfg_.noise) return s;
  s.f_B += b_a_ + cfg_.accel_sigma_discrete() * gauss3();
  s.w_B += b_g_ + cfg_.gyro_sigma_discrete() * gauss3();
  b_a_ += cfg_.accel_rw_sigma_discrete() * gauss3();
  b_g_ += cfg_.gyro_rw_sigma_discrete() * gauss3();
  return s;
}

}  // namespace nr5g::sim
