// batch_runner: the cores of every service chained in one process, without
// DDS, as fast as the CPU allows and bit-for-bit deterministic. It writes the
// same results layout as a DDS run (docs/evaluation.md), so the two can be
// compared. Today: robot_sim -> gnb_emulator -> ue_receiver; later stages
// plug in here.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <variant>

#include <CLI/CLI.hpp>

#include "nr5g/common/log.hpp"
#include "nr5g/common/scenario.hpp"
#include "nr5g/evaluator/results.hpp"
#include "nr5g/evaluator/tum.hpp"
#include "nr5g/gnb_emulator/bound_writer.hpp"
#include "nr5g/gnb_emulator/epoch_scheduler.hpp"
#include "nr5g/gnb_emulator/gnb_emulator.hpp"
#include "nr5g/robot_sim/csv_log.hpp"
#include "nr5g/robot_sim/sim_source.hpp"
#include "nr5g/ue_receiver/ue_receiver.hpp"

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

struct Counts {
  uint64_t truth = 0, imu = 0, odom = 0, epochs = 0, fixes = 0;
};

Counts run_one(const nr5g::Scenario& scenario, const std::string& out, double duration_s,
               const std::string& export_csv) {
  const auto sim_cfg = nr5g::sim::parse_robot_sim_config(scenario.root);
  const auto radio = nr5g::radio::parse_radio(scenario.root);
  const auto cells = nr5g::radio::parse_cells(scenario.root, radio);
  nr5g::gnb_emulator::GnbEmulator emulator(radio, cells, nr5g::gnb_emulator::parse_channel(scenario.root));
  nr5g::gnb_emulator::EpochScheduler scheduler(emulator.epoch_period_ns(), scenario.p_AinB);
  nr5g::ue_receiver::UeReceiver receiver(radio, cells, nr5g::ue_receiver::parse_ue_receiver(scenario.root));

  const nr5g::eval::ResultsLayout layout{out, scenario.name, scenario.profile};
  const double limit_s = duration_s > 0 ? duration_s : scenario.duration_s;
  const nr5g::time::Ns end_ns = limit_s > 0 ? nr5g::time::from_sec(limit_s) : INT64_MAX;
  CutSource source(nr5g::sim::make_sim_source(sim_cfg), end_ns);
  nr5g::eval::TumWriter gt(layout.ground_truth_tum());
  nr5g::eval::TumWriter gt_antenna(layout.scenario_dir() + "/ground_truth_antenna.tum");
  nr5g::gnb_emulator::BoundWriter bound(layout.scenario_dir() + "/bound.csv", cells);
  std::unique_ptr<nr5g::eval::TumWriter> fix_tum;
  Counts n;
  while (auto ev = source.next()) {
    if (const auto* s = std::get_if<nr5g::sim::TruthSample>(&*ev)) {
      ++n.truth;
      gt.write({s->stamp_ns, s->p_BinW, s->q_BtoW});
      gt_antenna.write({s->stamp_ns, s->p_BinW + s->q_BtoW * scenario.p_AinB, s->q_BtoW});
      for (const auto& e : scheduler.feed({s->stamp_ns, s->p_BinW, s->q_BtoW})) {
        ++n.epochs;
        const auto obs = emulator.epoch(e.epoch_index, e.stamp_ns, e.p_AinW);
        bound.write(nr5g::gnb_emulator::epoch_bound(e, obs, cells));
        if (obs.empty()) continue;  // every gNB in outage
        const auto r = receiver.process_epoch(obs, e.stamp_ns, e.stamp_ns);
        if (r.reason != nr5g::ue_receiver::RejectReason::None) continue;
        if (!fix_tum) fix_tum = std::make_unique<nr5g::eval::TumWriter>(layout.estimate_tum("ue_fix"));
        fix_tum->write({e.stamp_ns, r.fix.p_UinW, Eigen::Quaterniond::Identity()});
        ++n.fixes;
      }
    } else if (std::holds_alternative<nr5g::sim::ImuSample>(*ev)) {
      ++n.imu;
    } else {
      ++n.odom;
    }
  }
  gt.close();
  gt_antenna.close();
  bound.close();
  if (fix_tum) fix_tum->close();
  if (!export_csv.empty()) {
    CutSource src(nr5g::sim::make_sim_source(sim_cfg), end_ns);
    nr5g::sim::write_csv(export_csv + "/" + scenario.name, src);
    spdlog::info("sensor streams exported to {}/{}", export_csv, scenario.name);
  }
  return n;
}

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
        const auto t0 = nr5g::time::steady_now_ns();
        const Counts n = run_one(scenario, out, duration_s, export_csv);
        spdlog::info("{} / {}: {} truth, {} IMU, {} odometry samples, {} PRS epochs, {} fixes in {:.1f} s -> {}",
                     scenario.name, profile, n.truth, n.imu, n.odom, n.epochs, n.fixes,
                     nr5g::time::to_sec(nr5g::time::steady_now_ns() - t0), out + "/" + scenario.name);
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
