// Run health (docs/evaluation.md, "Run health"): whether one scenario x
// profile run left numbers worth printing. Computed from what the run left
// (streams.json, the TUM files, bound.csv's PRS epochs), not from the logs.
// Each failing check is one Cause in plain words ("ue_receiver fell behind:
// 82 % of fixes missing (3017 of 3680)"); a run with any cause failed, and
// nr5g_report marks its table cells and exits with kExitRunFailed.
// Findings below the thresholds are notes: reported, not failing.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "nr5g/evaluator/tum.hpp"

namespace nr5g::eval {

/// nr5g_report's exit status when the report was written but at least one
/// run failed its health check (0: every run ok; 1: error; 2: usage).
inline constexpr int kExitRunFailed = 3;

/// The thresholds (docs/evaluation.md lists them with the reasons).
struct HealthThresholds {
  /// Samples lost (header.seq gaps) on any nr5g/ stream the evaluator recorded.
  std::size_t max_lost_samples = 0;
  /// ue_fix: PRS epochs with a finite HEB (bound.csv) that have no fix.
  double max_missing_fix_fraction = 0.10;
  /// ue_fix: the median lag of a fix behind the IMU at the evaluator
  /// (streams.json behind_imu_s); beyond it the estimators drop fixes as
  /// too old (pose_fusion max_fix_latency_s).
  double max_fix_behind_imu_s = 1.5;
  /// ue_pose / localization: from their first sample on, samples over the ground truth's
  /// samples (both at the IMU rate) ...
  double min_pose_coverage = 0.90;
  /// ... and that first sample no later than max(this, max_start_fraction of the run) after
  /// the ground truth's first (the paper profile's smoother starts ~41 s in on paper_fr1).
  double max_start_s = 60.0;
  double max_start_fraction = 0.25;
  /// The sanity bound on the 2D error: min(divergence_max_m, divergence_paper_factor x the
  /// paper's RMSE for that method and frequency range, where the paper has one) ...
  double divergence_max_m = 50.0;
  double divergence_paper_factor = 100.0;
  /// ... exceeded (or a non-finite position) over more than this fraction of the scored samples.
  double max_divergent_fraction = 0.01;
};

/// One estimate the run is expected to leave, in table order.
struct ExpectedOutput {
  const char* stem;      // ue_fix
  const char* topic;     // nr5g/ue_fix
  const char* producer;  // ue_receiver
  bool required;         // a run without it failed
  enum class Rate { PrsEpoch, ImuSample, None } rate;
};
const std::vector<ExpectedOutput>& expected_outputs();

/// A pose flag that marks a degraded estimate (PoseEstimate.flags, counted by
/// the evaluator into streams.json "flags"; stream_stats.hpp names the bits).
/// Table-driven: a new flag (e.g. a divergence bit) is one more row.
struct DegradedFlagRule {
  const char* flag;           // the name in streams.json "flags"
  const char* words;          // "coasted without radio"
  double max_fraction;        // of the topic's samples
  bool plus_outage_fraction;  // allowance grows by the fraction of PRS epochs without a HEB (outages)
};
const std::vector<DegradedFlagRule>& degraded_flag_rules();

/// What the run left for one estimate.
struct EstimateFacts {
  std::string stem;
  bool present = false;                   // NAME.tum exists
  bool unfinished = false;                // NAME.tum.part left (the writer never closed it)
  std::size_t samples = 0;                // lines in NAME.tum
  std::size_t scored = 0;                 // samples inside the ground truth's span
  time::Ns first_ns = 0;                  // the first scored sample's stamp
  std::size_t reference_since_first = 0;  // reference samples from first_ns on
  double limit_m = 0.0;                   // the sanity bound on the 2D error
  std::size_t beyond = 0;                 // scored samples with |e_xy| > limit_m or a non-finite position
};

/// What the run left, as the checks need it.
struct RunFacts {
  std::string scenario, profile;
  std::size_t ground_truth_samples = 0;
  time::Ns ground_truth_first_ns = 0, ground_truth_last_ns = 0;
  bool have_bound = false;            // bound.csv
  std::size_t prs_epochs = 0;         // its rows
  std::size_t observable_epochs = 0;  // rows with a finite HEB (some gNB transmitted, position observable)
  std::vector<EstimateFacts> estimates;
  std::string streams_json;  // empty when absent
};

struct HealthCause {
  enum class Kind {
    Overload,    // the stack did not keep up: samples lost, an output late or thin
    Incomplete,  // an output is missing or unfinished
    Estimate,    // an estimate is wrong although it is there
  };
  Kind kind;
  std::string check;    // stream_loss | output_rate | output_missing | output_unfinished | diverged | pose_flags
  std::string subject;  // the stream or estimate, e.g. ue_fix, nr5g/imu
  std::string text;     // plain words, e.g. "ue_receiver fell behind: 82 % of fixes missing (3017 of 3680)"
};
const char* kind_name(HealthCause::Kind k);  // overload | incomplete | estimate

struct RunHealth {
  bool checked = false;             // false: never assessed (a default-constructed result)
  std::vector<HealthCause> causes;  // upstream first (losses, rates, missing, then estimates)
  std::vector<std::string> notes;   // below the thresholds, or a check that could not run
  bool ok() const { return causes.empty(); }
};

/// The sanity bound on the 2D error of `stem` in `scenario` (see HealthThresholds).
double divergence_limit_m(const std::string& scenario, const std::string& stem, const HealthThresholds& t = {});

/// present/samples/scored/beyond of one estimate against its reference track.
EstimateFacts estimate_facts(const std::string& stem, const std::vector<TumPose>& reference,
                             const std::vector<TumPose>& estimate, double limit_m);

/// Every check on one run.
RunHealth assess_run(const RunFacts& facts, const HealthThresholds& t = {});

}  // namespace nr5g::eval
