// nr5g_plots.py on the synthetic run: every figure is written and is a PNG.
#include <cstdlib>
#include <fstream>

#include <gtest/gtest.h>

#include "nr5g/evaluator/report.hpp"
#include "synthetic_run.hpp"

using namespace nr5g::eval;
namespace fs = std::filesystem;

namespace {

bool is_png(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  return in && std::string(magic + 1, 3) == "PNG" && fs::file_size(p) > 1000;
}

/// A small REM export as rem_mapper writes it ('#' header lines).
void write_rem(const fs::path& dir) {
  fs::create_directories(dir);
  std::ofstream g(dir / "rem_gnb1.csv");
  g << "# REM layer gnb 1, cell 2 m\n# x_m,y_m,mean_dbm,var_db2,count\n";
  std::ofstream all(dir / "rem_global.csv");
  all << "# global REM (paper Eq. 16)\n# x_m,y_m,rss_1,rss_2\n";
  for (int ix = 0; ix < 20; ++ix)
    for (int iy = 0; iy < 10; ++iy) {
      if ((ix + iy) % 7 == 0) continue;  // cells never visited are absent
      const double x = -20.0 + 2.0 * ix, y = -10.0 + 2.0 * iy;
      g << x << "," << y << "," << -60.0 - 0.2 * x << "," << 1.5 << "," << (ix % 4 + 1) << "\n";
      all << x << "," << y << "," << -60.0 - 0.2 * x << "," << (iy == 3 ? "nan" : std::to_string(-70.0 + 0.3 * y))
          << "\n";
    }
}

}  // namespace

TEST(Plots, ScriptWritesNonEmptyPngsForTheSyntheticRun) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib, numpy' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "/usr/bin/python3 lacks matplotlib/numpy (./nr5g setup installs them)";
  test::TempDir tmp("plots");
  test::make_synthetic_run(tmp.path);
  write_rem(tmp.path / "paper_fr1" / "default" / "rem");
  write_summary_json(evaluate_run(tmp.path.string()), (tmp.path / "summary.json").string());
  const std::string cmd = std::string("/usr/bin/python3 ") + NR5G_PLOTS_PY + " " + tmp.path.string() + " >" +
                          (tmp.path / "plots.log").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << std::ifstream(tmp.path / "plots.log").rdbuf();
  const fs::path d = tmp.path / "paper_fr1" / "default" / "plots";
  for (const char* f : {"trajectories.png", "errors.png", "rem_gnb1.png", "rem_global.png"})
    EXPECT_TRUE(is_png(d / f)) << d / f;
  EXPECT_TRUE(is_png(tmp.path / "paper_fr1" / "paper" / "plots" / "trajectories.png"));
  EXPECT_FALSE(fs::exists(tmp.path / "paper_fr1" / "paper" / "plots" / "rem_global.png"));
}
