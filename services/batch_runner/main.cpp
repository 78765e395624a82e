// batch_runner: the cores of every service chained in one process, without
// DDS, as fast as the CPU allows and bit-for-bit deterministic. It writes the
// same results layout as a DDS run (docs/evaluation.md), so the two can be
// compared. Today it drives robot_sim's core; later stages plug in here.
#include <variant>

#include <CLI/CLI.hpp>

#include "nr5g/common/log.hpp"
#include "nr5g/common/scenario.hpp"
#include "nr5g/evaluator/results.hpp"
#include "nr5g/evaluator/tum.hpp"
#include "nr5g/robot_sim/csv_log.hpp"
#include "nr5g/robot_sim/sim_source.hpp"

namespace {

/// Ends a source at `end_ns` (the scenario's duration_s cut).
class CutSource : public nr5g::sim::SensorSource {
 public:
  CutSource(std::unique_ptr<nr5g::sim::SensorSource> inner, nr5g::time::Ns end_ns)
      : inner_(std::move(inner)), end_ns_(end_ns) {}
  std::optional<nr5g::sim::SensorEvent> next() override {
    auto ev = inner_->next();
    if (ev && nr5g::sim::stamp_of(*ev) > end_ns_) ev.reset();
    return ev;
  }

 private:
  std::unique_ptr<nr5g::sim::SensorSource> inner_;
  nr5g::time::Ns end_ns_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("nr5g-sam batch runner: the whole pipeline in one process, no DDS", "batch_runner");
  std::vector<std::string> scenarios{"paper_fr1"};
  std::vector<std::string> profiles{"default"};
  std::string out = "results/batch";
  std::string export_csv;
  double duration_s = 0.0;
  app.add_option("--scenario,-s", scenarios, "scenario names or paths (several allowed)")->capture_default_str();
  app.add_option("--profile,-p", profiles, "profiles: default, paper (several allowed)")->capture_default_str();
  app.add_option("--out,-o", out, "run directory")->capture_default_str();
  app.add_option("--export-csv", export_csv, "also write the sensor streams as replayable CSV into DIR/<scenario>");
  app.add_option("--duration", duration_s, "stop after this much scenario time, s (default: the scenario's duration_s)")
      ->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);
  nr5g::log::init("batch_runner");

  try {
    for (const auto& scenario_name : scenarios) {
      for (const auto& profile : profiles) {
        const nr5g::Scenario scenario = nr5g::load_scenario(scenario_name, profile);
        const auto cfg = nr5g::sim::parse_robot_sim_config(scenario.root);
        const nr5g::eval::ResultsLayout layout{out, scenario.name, scenario.profile};
        const double limit_s = duration_s > 0 ? duration_s : scenario.duration_s;
        const nr5g::time::Ns end_ns = limit_s > 0 ? nr5g::time::from_sec(limit_s) : INT64_MAX;
        CutSource source(nr5g::sim::make_sim_source(cfg), end_ns);
        nr5g::eval::TumWriter gt(layout.ground_truth_tum());
        uint64_t imu = 0, odom = 0;
        while (auto ev = source.next()) {
          if (const auto* s = std::get_if<nr5g::sim::TruthSample>(&*ev))
            gt.write({s->stamp_ns, s->p_BinW, s->q_BtoW});
          else if (std::holds_alternative<nr5g::sim::ImuSample>(*ev))
            ++imu;
          else
            ++odom;
        }
        gt.close();
        spdlog::info("{} / {}: {} ground-truth poses, {} IMU, {} odometry samples -> {}", scenario.name, profile,
                     gt.count(), imu, odom, layout.scenario_dir());
        if (!export_csv.empty()) {
          CutSource src(nr5g::sim::make_sim_source(cfg), end_ns);
          nr5g::sim::write_csv(export_csv + "/" + scenario.name, src);
          spdlog::info("sensor streams exported to {}/{}", export_csv, scenario.name);
        }
      }
    }
  } catch (const nr5g::config::ConfigError& e) {
    spdlog::critical("configuration error: {}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::critical("fatal: {}", e.what());
    return 1;
  }
  return 0;
}
