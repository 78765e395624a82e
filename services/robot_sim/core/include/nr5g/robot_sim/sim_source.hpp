// The simulated world as a SensorSource: ground truth, IMU and wheel odometry
// merged in time order, deterministic by the scenario seed.
#pragma once

#include <cstdint>
#include <memory>

#include "nr5g/robot_sim/config.hpp"
#include "nr5g/robot_sim/samples.hpp"

namespace nr5g::sim {

/// Independent random streams per sensor derived from the scenario seed.
enum class Stream : uint64_t { kImu = 1, kWheelOdom = 2 };
uint64_t stream_seed(uint64_t seed, Stream stream);

/// Streams run from stamp 0 to Trajectory::duration_ns() inclusive, each at
/// stamps k * round(1e9 / rate_hz). Same config and seed: bit-identical events.
std::unique_ptr<SensorSource> make_sim_source(const RobotSimConfig& cfg);

}  // namespace nr5g::sim
