// nr5g_pcrb: the radio-inertial PCRB of a run already made (its bound.csv),
// with the whole error model of its scenario and, with --breakdown, with
// each of the world's nuisance blocks left out in turn: what each error of
// the world costs the best estimator (docs/evaluation.md, "PCRB").
// Exit status: 0 done; 1 error (unreadable bound.csv, bad scenario); 2 usage.
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "nr5g/evaluator/pcrb.hpp"
#include "nr5g/pipeline/run_config.hpp"

int main(int argc, char** argv) {
  CLI::App app("nr5g-sam PCRB of a run, and what each error of the world costs it", "nr5g_pcrb");
  std::string run_dir, scenario_name, profile = "default";
  bool breakdown = false;
  app.add_option("--run", run_dir, "run directory (batch_runner --out) holding <scenario>/bound.csv")->required();
  app.add_option("--scenario", scenario_name, "scenario name or path")->required();
  app.add_option("--profile", profile, "default | paper")->capture_default_str();
  app.add_flag("--breakdown", breakdown, "also the bound with each nuisance block left out in turn");
  CLI11_PARSE(app, argc, argv);
  try {
    const nr5g::pipeline::RunConfig run = nr5g::pipeline::load_run_config(scenario_name, profile);
    nr5g::eval::PcrbModel full = nr5g::pipeline::pcrb_model(run);
    const std::string bound = run_dir + "/" + run.scenario.name + "/bound.csv";
    const auto epochs = nr5g::eval::read_range_bounds(bound);
    if (!epochs.empty() && (full.end_ns == 0 || epochs.back().stamp_ns < full.end_ns))
      full.end_ns = epochs.back().stamp_ns;
    std::vector<std::pair<std::string, nr5g::eval::PcrbModel>> variants{{"the world's error model", full}};
    if (breakdown) {
      auto without = [&](const char* what, auto&& change) {
        nr5g::eval::PcrbModel m = full;
        change(m);
        variants.emplace_back(std::string("without ") + what, m);
      };
      without("gNB sync error and Tx TEGs", [](auto& m) { m.sync_static_sigma_m = m.sync_drift_sigma_m = 0.0; });
      without("UE clock wander", [](auto& m) { m.clock_p0.setZero(); });
      without("UE clock offset and Rx TEG", [](auto& m) { m.common_static_sigma_m = 0.0; });
      without("survey error", [](auto& m) { m.survey_horizontal_sigma_m = m.survey_vertical_sigma_m = 0.0; });
      without("NLoS excess", [](auto& m) { m.nlos_excess_sigma_m = 0.0; });
      without("any of them (LoS CRLB and IMU only)", [](auto& m) {
        m.sync_static_sigma_m = m.sync_drift_sigma_m = m.common_static_sigma_m = 0.0;
        m.clock_p0.setZero();
        m.survey_horizontal_sigma_m = m.survey_vertical_sigma_m = m.nlos_excess_sigma_m = 0.0;
      });
    }
    std::printf("PCRB of %s (%s), %zu epochs: RMS over the stamps with a known heading\n", run.scenario.name.c_str(),
                profile.c_str(), epochs.size());
    std::printf("| model | base 2D (m) | antenna 2D (m) |\n|---|---|---|\n");
    for (const auto& [name, m] : variants) {
      const auto st = nr5g::eval::pcrb_rms(nr5g::eval::radio_inertial_pcrb(m, epochs));
      std::printf("| %s | %.4g | %.4g |\n", name.c_str(), st.base_rms_m, st.antenna_rms_m);
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nr5g_pcrb: %s\n", e.what());
    return 1;
  }
  return 0;
}
