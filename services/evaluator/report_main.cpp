// nr5g_report RUN_DIR: the scores of a run, recomputed from its files
// (docs/evaluation.md). Writes RUN_DIR/summary.json and RUN_DIR/report.md,
// prints the paper's Table 1/2 layout (prior/post segments) for each scenario
// and the run health (health.hpp). Exit status: 0 every run ok; 3
// (kExitRunFailed) the report was written but a run failed its health check;
// 1 an error (nothing scored, unreadable files); 2 usage.
#include <cstdio>
#include <string>

#include "nr5g/evaluator/report.hpp"

int main(int argc, char** argv) {
  if (argc != 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::fprintf(stderr,
                 "usage: nr5g_report RUN_DIR   (e.g. results/latest)\n"
                 "  writes RUN_DIR/summary.json and RUN_DIR/report.md, prints the Table 1/2-style tables\n"
                 "  and the run health; exit status 0: every run ok, %d: a run failed its health check\n"
                 "  (causes printed, FAILED cells), 1: error, 2: usage\n",
                 nr5g::eval::kExitRunFailed);
    return argc == 2 ? 0 : 2;
  }
  const std::string run = argv[1];
  try {
    const auto rep = nr5g::eval::evaluate_run(run);
    if (rep.scenarios.empty()) {
      std::fprintf(stderr, "nr5g_report: no <scenario>/ground_truth.tum under %s\n", run.c_str());
      return 1;
    }
    nr5g::eval::write_summary_json(rep, run + "/summary.json");
    nr5g::eval::write_report_markdown(rep, run + "/report.md");
    std::fputs(nr5g::eval::console_tables(rep).c_str(), stdout);
    std::printf("\n(wrote %s/summary.json and %s/report.md)\n", run.c_str(), run.c_str());
    std::fputs(nr5g::eval::console_health(rep).c_str(), stdout);
    return rep.exit_code();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nr5g_report: %s\n", e.what());
    return 1;
  }
}
