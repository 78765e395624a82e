// A run's scores, recomputed from its files (docs/evaluation.md): per
// scenario and profile, each estimate's 2D error (Eq. 17) over the whole run
// and the prior/post segments (segments.hpp), the HEB bound, and the stream
// statistics the evaluator service left (streams.json). nr5g_report writes
// them as summary.json and report.md and prints the Table 1/2-style tables.
#pragma once

#include <string>
#include <vector>

#include "nr5g/evaluator/bound.hpp"
#include "nr5g/evaluator/health.hpp"
#include "nr5g/evaluator/metrics.hpp"
#include "nr5g/evaluator/pcrb.hpp"
#include "nr5g/evaluator/segments.hpp"

namespace nr5g::eval {

/// The estimates a profile folder may hold, in table order, with the paper's
/// name for each. ue_fix is scored against the antenna's ground truth.
struct EstimateKind {
  const char* file_stem;  // ue_fix
  const char* label;      // 5G positioning
};
const std::vector<EstimateKind>& estimate_kinds();

struct EstimateResult {
  std::string name;       // file stem, e.g. localization
  std::string reference;  // ground_truth.tum | ground_truth_antenna.tum
  TrackSummary track;     // the whole file
  Error2d whole, prior, post;
  /// The PCRB over the same scored spans (base-point estimates, pcrb.csv present).
  bool have_pcrb = false;
  PcrbStats pcrb_whole, pcrb_prior, pcrb_post;
};

struct ProfileResult {
  std::string name;  // default | paper
  std::vector<EstimateResult> estimates;
  std::string streams_json;  // streams.json's text, empty when absent
  RunHealth health;          // health.hpp: the run's checks; !ok() marks its cells FAILED
};

struct ScenarioResult {
  std::string name;
  TrackSummary ground_truth;
  time::Ns gt_first_ns = 0, gt_last_ns = 0;
  bool have_antenna = false;  // ground_truth_antenna.tum present
  Segments segments;
  /// What the scenario's world idealises (its `idealisations:`), printed
  /// beside its figures; `idealisations_known`: the scenario file was found.
  std::vector<std::string> idealisations;
  bool idealisations_known = false;
  bool have_bound = false;
  BoundStats bound_whole, bound_prior, bound_post;
  bool have_pcrb = false;                       // pcrb.csv present (docs/evaluation.md, "PCRB")
  PcrbStats pcrb_whole, pcrb_prior, pcrb_post;  // over the whole ground truth span
  std::vector<ProfileResult> profiles;          // sorted by name
};

struct RunReport {
  std::string run_dir;
  std::vector<ScenarioResult> scenarios;  // sorted by name
  /// <scenario>/ folders with ground_truth.tum.part but no ground_truth.tum: not scored, failed.
  std::vector<std::string> unfinished_scenarios;

  const ProfileResult* profile(const ScenarioResult& s, const std::string& name) const;
  /// Every run passed its health check (and no scenario was left unfinished).
  bool healthy() const;
  /// nr5g_report's exit status for a written report: 0, or kExitRunFailed.
  int exit_code() const { return healthy() ? 0 : kExitRunFailed; }
};

/// Scores every <scenario>/ with a ground_truth.tum under run_dir. The split
/// comes from <scenario>/segments.json, else from the scenario's config
/// (config/scenarios/<scenario>.yaml, noted as the source), else none.
/// Throws std::runtime_error on unreadable files.
RunReport evaluate_run(const std::string& run_dir);

/// summary.json (schema in docs/evaluation.md). Throws std::runtime_error.
void write_summary_json(const RunReport& report, const std::string& path);
std::string summary_json(const RunReport& report);

/// report.md: the Table 1/2-style tables, the detail per estimate and the
/// streams, with the metric definitions.
std::string report_markdown(const RunReport& report);
void write_report_markdown(const RunReport& report, const std::string& path);

/// The compact tables nr5g_report prints (the Table 1/2 layout). A failed
/// run's cells read "FAILED [k]", the causes below the table; a clean run's
/// tables are as they were before the health checks.
std::string console_tables(const RunReport& report);

/// The health lines nr5g_report prints after the tables: "run health: ok
/// (N runs)", or one "  FAILED <scenario>/<profile> [<kind>]: <cause>" line
/// per cause, upstream causes first, then the notes.
std::string console_health(const RunReport& report);

}  // namespace nr5g::eval
