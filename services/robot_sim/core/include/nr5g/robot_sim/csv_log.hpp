// CSV logs: export of a source and replay of a recorded run. One file per
// stream in a directory: ground_truth.csv, imu.csv, wheel_odom.csv, each with
// a header row, stamp_ns as an integer and every other value printed with
// %.17g (replay reproduces the doubles exactly). Format: docs/robot_sim.md.
#pragma once

#include <memory>
#include <string>

#include "nr5g/robot_sim/samples.hpp"

namespace nr5g::sim {

extern const char* const kGroundTruthCsvHeader;
extern const char* const kImuCsvHeader;
extern const char* const kWheelOdomCsvHeader;

/// Reads the three files lazily and merges them in time order (ties: truth,
/// imu, odom). Throws std::runtime_error naming file and line on a missing
/// file, a wrong header, a malformed row or a stamp going backwards.
std::unique_ptr<SensorSource> make_csv_replay_source(const std::string& dir);

/// Drains `src` into the three files under `dir` (created if needed).
/// Throws std::runtime_error when a file cannot be written.
void write_csv(const std::string& dir, SensorSource& src);

}  // namespace nr5g::sim
