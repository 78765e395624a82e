// nr5g_report RUN_DIR: the tables of a run, recomputed from its TUM files.
// (The paper's Table 1/2 layout with prior/post segments arrives with the
// full evaluator; today: ground truth coverage and each estimate's 2D error.)
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "nr5g/evaluator/metrics.hpp"

namespace fs = std::filesystem;

namespace {

/// RMS over epochs of bound.csv's heb_m column (NaN rows: no bound), or NaN.
double rms_heb(const fs::path& bound_csv) {
  std::ifstream in(bound_csv);
  std::string line;
  if (!in || !std::getline(in, line)) return std::nan("");
  double sum2 = 0.0;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    std::istringstream is(line);
    std::string cell;
    for (int col = 0; col < 5 && std::getline(is, cell, ','); ++col)
      if (col == 4) {
        const double v = std::strtod(cell.c_str(), nullptr);
        if (std::isfinite(v)) {
          sum2 += v * v;
          ++n;
        }
      }
  }
  return n ? std::sqrt(sum2 / static_cast<double>(n)) : std::nan("");
}

}  // namespace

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
      // 5G fixes locate the UE antenna: score them against its true track.
      const bool have_antenna = fs::exists(sdir / "ground_truth_antenna.tum");
      const auto gt_antenna = have_antenna ? nr5g::eval::read_tum((sdir / "ground_truth_antenna.tum").string()) : gt;
      const double heb = rms_heb(sdir / "bound.csv");
      std::vector<fs::path> files;
      for (const auto& p : fs::recursive_directory_iterator(sdir))
        if (p.path().extension() == ".tum" && p.path().parent_path() != sdir) files.push_back(p.path());
      // (ground_truth*.tum sit in the scenario folder itself and are not estimates)
      std::sort(files.begin(), files.end());
      for (const auto& f : files) {
        if (!header) {
          std::printf("\n| scenario | profile | estimate | samples | rate Hz | 2D RMSE m | mean m | std m | max m | bound (HEB, RMS) m | RMSE / HEB |\n");
          std::printf("|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
          header = true;
        }
        const auto est = nr5g::eval::read_tum(f.string());
        const auto s = nr5g::eval::summarize(est);
        const bool is_fix = f.stem() == "ue_fix";
        const auto e = nr5g::eval::error_2d(is_fix ? gt_antenna : gt, est);
        char bound[32] = "-", ratio[32] = "-";
        if (std::isfinite(heb) && heb > 0) {
          std::snprintf(bound, sizeof bound, "%.3g", heb);
          std::snprintf(ratio, sizeof ratio, "%.2f", e.rmse_m / heb);
        }
        std::printf("| %s | %s | %s | %zu | %.1f | %.4g | %.4g | %.4g | %.4g | %s | %s |\n", sdir.filename().c_str(),
                    f.parent_path().filename().c_str(), f.stem().c_str(), s.count, s.rate_hz, e.rmse_m, e.mean_m,
                    e.std_m, e.max_m, bound, ratio);
      }
    }
    if (!header) std::printf("\n(no estimates recorded in this run yet)\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nr5g_report: %s\n", e.what());
    return 1;
  }
  return 0;
}
