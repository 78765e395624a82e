#include "nr5g/robot_sim/sim_source.hpp"

#include "nr5g/robot_sim/imu_model.hpp"
#include "nr5g/robot_sim/trajectory.hpp"
#include "nr5g/robot_sim/wheel_odom_model.hpp"

namespace nr5g::sim {

SensorSource::~SensorSource() = default;

time::Ns stamp_of(const SensorEvent& e) {
  return std::visit([](const auto& s) { return s.stamp_ns; }, e);
}

uint64_t stream_seed(uint64_t seed, Stream stream) {
  // splitmix64 of (seed, stream): well-separated mt19937_64 seeds per sensor.
  uint64_t z = seed + 0x9E3779B97F4A7C15ull * (static_cast<uint64_t>(stream) + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

namespace {

class SimSource final : public SensorSource {
 public:
  explicit SimSource(const RobotSimConfig& cfg)
      : traj_(cfg),
        imu_(cfg.imu, stream_seed(cfg.seed, Stream::kImu)),
        odom_(cfg.wheel_odom, stream_seed(cfg.seed, Stream::kWheelOdom)),
        period_{cfg.ground_truth.period_ns(), cfg.imu.period_ns(), cfg.wheel_odom.period_ns()} {}

  std::optional<SensorEvent> next() override {
    // The stream with the earliest next stamp; ties go to the lower index
    // (truth, imu, odom).
    int best = 0;
    for (int i = 1; i < 3; ++i)
      if (k_[i] * period_[i] < k_[best] * period_[best]) best = i;
    const time::Ns t = k_[best] * period_[best];
    if (t > traj_.duration_ns()) return std::nullopt;
    ++k_[best];
    const TruthSample& truth = truth_at(t);
    switch (best) {
      case 0:
        return SensorEvent(truth);
      case 1:
        return SensorEvent(imu_.measure(truth));
      default:
        return SensorEvent(odom_.measure(truth));
    }
  }

 private:
  // The streams share stamps (200/200/50 Hz): evaluate the trajectory once.
  const TruthSample& truth_at(time::Ns t) {
    if (!cached_ || cache_.stamp_ns != t) {
      cache_ = traj_.at(t);
      cached_ = true;
    }
    return cache_;
  }

  Trajectory traj_;
  ImuModel imu_;
  WheelOdomModel odom_;
  time::Ns period_[3];
  time::Ns k_[3] = {0, 0, 0};
  TruthSample cache_;
  bool cached_ = false;
};

}  // namespace

std::unique_ptr<SensorSource> make_sim_source(const RobotSimConfig& cfg) { return std::make_unique<SimSource>(cfg); }

}  // namespace nr5g::sim
