// nr5g_report RUN_DIR: the scores of a run, recomputed from its files
// (docs/evaluation.md). Writes RUN_DIR/summary.json and RUN_DIR/report.md and
// prints the paper's Table 1/2 layout (prior/post segments) for each scenario.
#include <cstdio>
#include <string>

#include "nr5g/evaluator/report.hpp"

int main(int argc, char** argv) {
  if (argc != 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::fprintf(stderr,
                 "usage: nr5g_report RUN_DIR   (e.g. results/latest)\n"
                 "  writes RUN_DIR/summary.json and RUN_DIR/report.md, prints the Table 1/2-style tables\n");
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
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nr5g_report: %s\n", e.what());
    return 1;
  }
  return 0;
}
