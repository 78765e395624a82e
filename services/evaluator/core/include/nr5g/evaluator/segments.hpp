// The prior/post segments of the paper's Tables 1-2. The paper splits its
// run where LIO-SAM failed: when the robot leaves the barn into the open,
// featureless left half (sec. 5, Figs. 9-10). Our trajectory has the same
// event at a known time, robot_sim's Trajectory::split_ns(): the first time
// the base's x < world.barn_x_m[0]. Prior = stamps < split, post = >= split.
//
// The split is stored in the run as <scenario>/segments.json (written by
// whoever writes ground_truth.tum), so a run folder scores on its own.
#pragma once

#include <string>

#include "nr5g/common/scenario.hpp"
#include "nr5g/common/time.hpp"
#include "nr5g/robot_sim/config.hpp"

namespace nr5g::eval {

struct Segments {
  bool known = false;         // false: no split available, prior/post not scored
  time::Ns split_ns = 0;      // first stamp of the post segment
  double barn_x_min_m = 0.0;  // the rule's threshold (for the record)
  std::string source;         // where the split came from (file or config)
};

/// The scenario's split, from its robot_sim configuration (parsed once by
/// the caller: pipeline::RunConfig::sim).
Segments segments_of(const std::string& scenario_name, const sim::RobotSimConfig& sim);

/// <scenario>/segments.json: {"schema", "split_ns", "split_s", "barn_x_min_m", "rule"}.
/// Written through NAME.part and renamed; throws std::runtime_error.
void write_segments_json(const std::string& path, const Segments& segments);
/// Throws std::runtime_error naming the file on a missing or malformed key.
Segments read_segments_json(const std::string& path);

/// segments_of() into <run>/<scenario>/segments.json: one call for the
/// evaluator service and the batch runner.
void write_segments(const std::string& run_dir, const Scenario& scenario, const sim::RobotSimConfig& sim);

}  // namespace nr5g::eval
