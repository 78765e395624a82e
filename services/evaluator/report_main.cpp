// nr5g_report RUN_DIR: the tables of a run, recomputed from its TUM files.
// (The paper's Table 1/2 layout with prior/post segments arrives with the
// full evaluator; today: ground truth coverage and each estimate's 2D error.)
#include <cstdio>
#include <filesystem>

#include "nr5g/evaluator/metrics.hpp"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  if (argc != 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::fprintf(stderr, "usage: nr5g_report RUN_DIR   (e.g. results/latest)\n");
    return argc == 2 ? 0 : 2;
  }
  const fs::path run(argv[1]);
  if (!fs::is_directory(run)) {
    std::fprintf(stderr, "nr5g_report: %s is not a directory\n", argv[1]);
    return 2;
  }
  std::vector<fs::path> scenarios;
  for (const auto& d : fs::directory_iterator(run))
    if (d.is_directory() && fs::exists(d.path() / "ground_truth.tum")) scenarios.push_back(d.path());
  std::sort(scenarios.begin(), scenarios.end());
  if (scenarios.empty()) {
    std::fprintf(stderr, "nr5g_report: no <scenario>/ground_truth.tum under %s\n", argv[1]);
    return 1;
  }
  try {
    std::printf("\n| scenario | ground truth | samples | duration s | rate Hz | path m | x range m | y range m | z range m |\n");
    std::printf("|---|---|---:|---:|---:|---:|---|---|---|\n");
    for (const auto& sdir : scenarios) {
      const auto gt = nr5g::eval::read_tum((sdir / "ground_truth.tum").string());
      const auto s = nr5g::eval::summarize(gt);
      std::printf("| %s | ground_truth.tum | %zu | %.2f | %.1f | %.1f | [%.1f, %.1f] | [%.1f, %.1f] | [%.2f, %.2f] |\n",
                  sdir.filename().c_str(), s.count, s.duration_s, s.rate_hz, s.path_length_m, s.x_min, s.x_max,
                  s.y_min, s.y_max, s.z_min, s.z_max);
    }
    bool header = false;
    for (const auto& sdir : scenarios) {
      const auto gt = nr5g::eval::read_tum((sdir / "ground_truth.tum").string());
      std::vector<fs::path> files;
      for (const auto& p : fs::recursive_directory_iterator(sdir))
        if (p.path().extension() == ".tum" && p.path().parent_path() != sdir) files.push_back(p.path());
      std::sort(files.begin(), files.end());
      for (const auto& f : files) {
        if (!header) {
          std::printf("\n| scenario | profile | estimate | samples | rate Hz | 2D RMSE m | mean m | std m | max m |\n");
          std::printf("|---|---|---|---:|---:|---:|---:|---:|---:|\n");
          header = true;
        }
        const auto est = nr5g::eval::read_tum(f.string());
        const auto s = nr5g::eval::summarize(est);
        const auto e = nr5g::eval::error_2d(gt, est);
        std::printf("| %s | %s | %s | %zu | %.1f | %.3f | %.3f | %.3f | %.3f |\n", sdir.filename().c_str(),
                    f.parent_path().filename().c_str(), f.stem().c_str(), s.count, s.rate_hz, e.rmse_m, e.mean_m,
                    e.std_m, e.max_m);
      }
    }
    if (!header) std::printf("\n(no estimates recorded in this run yet)\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nr5g_report: %s\n", e.what());
    return 1;
  }
  return 0;
}
