#include "nr5g/evaluator/segments.hpp"

#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "nr5g/evaluator/results.hpp"
#include "nr5g/robot_sim/config.hpp"
#include "nr5g/robot_sim/trajectory.hpp"
#include "write_file.hpp"

namespace nr5g::eval {

namespace {
constexpr const char* kSchema = "nr5g-sam/segments/1";
constexpr const char* kRule =
    "prior: stamp < split_ns; post: stamp >= split_ns; split_ns = the first time the base's x < "
    "barn_x_min_m (the robot enters the open left half, where the paper's LIO-SAM failed; "
    "robot_sim Trajectory::split_ns)";
}  // namespace

Segments segments_of(const std::string& scenario_name, const sim::RobotSimConfig& cfg) {
  const sim::Trajectory traj(cfg);
  Segments s;
  s.known = true;
  s.split_ns = traj.split_ns();
  s.barn_x_min_m = cfg.world.barn_x_min_m;
  s.source = "robot_sim trajectory of scenario " + scenario_name;
  return s;
}

void write_segments_json(const std::string& path, const Segments& s) {
  nlohmann::ordered_json j;
  j["schema"] = kSchema;
  j["split_ns"] = s.split_ns;
  j["split_s"] = time::to_sec(s.split_ns);
  j["barn_x_min_m"] = s.barn_x_min_m;
  j["rule"] = kRule;
  j["source"] = s.source;
  detail::write_file_atomic(path, j.dump(2) + "\n");
}

Segments read_segments_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  try {
    const auto j = nlohmann::json::parse(in);
    Segments s;
    s.known = true;
    s.split_ns = j.at("split_ns").get<time::Ns>();
    s.barn_x_min_m = j.value("barn_x_min_m", 0.0);
    s.source = "segments.json";
    return s;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

void write_segments(const std::string& run_dir, const Scenario& scenario, const sim::RobotSimConfig& sim) {
  const ResultsLayout layout{run_dir, scenario.name, scenario.profile};
  write_segments_json(layout.scenario_dir() + "/segments.json", segments_of(scenario.name, sim));
}

}  // namespace nr5g::eval
