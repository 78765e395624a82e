// nr5g_mc_report: the Monte Carlo figures of drops already run (`./nr5g eval`
// runs them, then this). Reads DIR/seed-<N>/ (batch_runner --out, with the
// driver's exit_code and wall_s files) for each seed of the scenario's
// declared set, writes DIR/summary.json, DIR/report.md and DIR/cdf.csv
// (docs/evaluation.md, "Monte Carlo evaluation"), prints the figures.
// Exit status: 0 every drop clean; 3 written, but a drop failed, lost data or
// diverged; 1 error; 2 usage or configuration.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <CLI/CLI.hpp>

#include "nr5g/common/drop_seeds.hpp"
#include "nr5g/evaluator/health.hpp"
#include "nr5g/evaluator/monte_carlo.hpp"

namespace {

void write_text(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".part";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + tmp);
  }
  std::filesystem::rename(tmp, path);
}

/// The first number in FILE, or `fallback` when it is absent or unreadable.
double read_number(const std::string& path, double fallback) {
  std::ifstream in(path);
  double v = fallback;
  if (!(in >> v)) return fallback;
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("nr5g-sam Monte Carlo report: pools the drops under DIR (docs/evaluation.md)", "nr5g_mc_report");
  std::string scenario_name, profile = "default", set = "evaluation", dir;
  std::size_t n_seeds = 0;
  double window_s = 0.5;
  app.add_option("--scenario", scenario_name, "scenario name or path")->required();
  app.add_option("--profile", profile, "default | paper")->capture_default_str();
  app.add_option("--set", set, "which declared seeds: evaluation | tuning")
      ->check(CLI::IsMember({"evaluation", "tuning"}))
      ->capture_default_str();
  app.add_option("--seeds", n_seeds, "the first N seeds of the set (default: all)");
  bool list_seeds = false;
  app.add_flag("--list-seeds", list_seeds, "print the seeds of the set (one a line) and exit; --dir not needed");
  app.add_option("--dir", dir, "the eval directory holding seed-<N>/");
  app.add_option("--window", window_s, "availability window, s")->check(CLI::PositiveNumber)->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  nr5g::eval::mc::McConfig cfg;
  try {
    const nr5g::Scenario sc = nr5g::load_scenario(scenario_name, profile);
    const nr5g::SeedDeclaration decl = nr5g::seed_declaration(sc);
    if (!decl.declared()) {
      std::fprintf(stderr, "nr5g_mc_report: %s declares no `seeds:` (tuning and evaluation)\n", sc.name.c_str());
      return 2;
    }
    const auto& all = set == "tuning" ? decl.tuning : decl.evaluation;
    if (n_seeds > all.size()) {
      std::fprintf(stderr, "nr5g_mc_report: --seeds %zu but %s declares %zu %s seeds\n", n_seeds, sc.name.c_str(),
                   all.size(), set.c_str());
      return 2;
    }
    cfg.scenario = sc.name;
    cfg.profile = profile;
    cfg.seed_set = set;
    cfg.seeds.assign(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(n_seeds ? n_seeds : all.size()));
    cfg.idealisations = nr5g::idealisations(sc);
    cfg.window_ns = nr5g::time::from_sec(window_s);
    cfg.write_drop_reports = true;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nr5g_mc_report: configuration error: %s\n", e.what());
    return 2;
  }
  if (list_seeds) {
    for (const uint64_t s : cfg.seeds) std::printf("%llu\n", static_cast<unsigned long long>(s));
    return 0;
  }
  if (dir.empty()) {
    std::fprintf(stderr, "nr5g_mc_report: --dir is required\n");
    return 2;
  }
  try {
    std::vector<nr5g::eval::mc::DropInput> drops;
    for (const uint64_t s : cfg.seeds) {
      nr5g::eval::mc::DropInput d;
      d.seed = s;
      d.run_dir = dir + "/seed-" + std::to_string(s);
      d.exit_code = static_cast<int>(read_number(d.run_dir + "/exit_code", -1));
      d.wall_s = read_number(d.run_dir + "/wall_s", -1);
      drops.push_back(d);
    }
    const auto rep = nr5g::eval::mc::evaluate_drops(cfg, drops);
    write_text(dir + "/summary.json", nr5g::eval::mc::mc_summary_json(rep));
    write_text(dir + "/report.md", nr5g::eval::mc::mc_report_markdown(rep));
    write_text(dir + "/cdf.csv", nr5g::eval::mc::mc_cdf_csv(rep));
    std::fputs(nr5g::eval::mc::mc_console(rep).c_str(), stdout);
    std::printf("(wrote %s/summary.json, report.md, cdf.csv)\n", dir.c_str());
    return rep.ok() ? 0 : nr5g::eval::kExitRunFailed;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nr5g_mc_report: %s\n", e.what());
    return 1;
  }
}
