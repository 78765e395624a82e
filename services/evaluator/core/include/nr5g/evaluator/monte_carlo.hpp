// Monte Carlo evaluation over drops (docs/evaluation.md, "Monte Carlo
// evaluation"): a drop is one batch run of a scenario and profile with every
// random stream seeded from one drop seed (nr5g/common/drop_seeds.hpp). The
// statistics pool the horizontal errors of every drop and summarise each
// drop on its own:
//   - the CDF of the horizontal error |e_xy|, pooled over every scored
//     sample of every drop: nearest-rank percentiles p50, p67, p80, p90, p95
//     and the maximum;
//   - the RMSE of each drop (paper Eq. 17, metrics.hpp), then its mean and
//     sample standard deviation (n - 1) across drops;
//   - availability: the fraction of the ground-truth grid (every
//     ground_truth.tum stamp) at which the estimate has a sample at most
//     `window` old (stamp in [t - window, t]);
//   - NEES of the horizontal position, e^T P^-1 e (2 dof), where the drop
//     left the estimate's covariance (NAME.cov.csv, batch_runner
//     --covariance); ANEES = the mean NEES per dof pooled over samples and
//     drops.
// No DDS, no processes: the files of the drops in, figures out.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nr5g/common/time.hpp"
#include "nr5g/evaluator/tum.hpp"

namespace nr5g::eval::mc {

/// Nearest-rank percentile of an ascending sample: x_(k), k = ceil(p / 100 n)
/// (1-based, at least 1); p in (0, 100]. p = 100 is the maximum. Throws
/// std::invalid_argument on an empty sample or p outside (0, 100].
double percentile_nearest_rank(const std::vector<double>& sorted, double p);

/// The percentiles the report prints (NaN when n == 0).
struct ErrorCdf {
  std::size_t n = 0;
  double p50, p67, p80, p90, p95, max;
};
/// Sorts `errors` (ascending, in place) and takes its percentiles.
ErrorCdf error_cdf(std::vector<double>& errors);

/// Mean and sample standard deviation (divisor n - 1; 0 for n == 1, NaN for n == 0).
struct MeanStd {
  std::size_t n = 0;
  double mean, std;
};
MeanStd mean_std(const std::vector<double>& v);

/// |e_xy| of each estimate sample against `gt` interpolated at its stamp
/// (the samples error_2d() scores, in the same order), with the error vector.
struct ScoredSample {
  std::size_t index;  // into est
  time::Ns stamp_ns;
  Eigen::Vector2d e_xy;
};
std::vector<ScoredSample> scored_samples(const std::vector<TumPose>& gt, const std::vector<TumPose>& est);

/// Ground-truth grid points (every stamp of `gt`) and those at which `est`
/// (ascending stamps) has a sample with stamp in [t - window_ns, t].
struct Availability {
  std::size_t grid = 0, available = 0;
  double fraction() const;  // available / grid, NaN for an empty grid
};
Availability availability(const std::vector<TumPose>& gt, const std::vector<TumPose>& est, time::Ns window_ns);

/// One row of NAME.cov.csv: the horizontal position covariance of the
/// estimate sample at `stamp_ns`, m^2.
struct CovSample {
  time::Ns stamp_ns;
  Eigen::Matrix2d cov;
};
/// Reads NAME.cov.csv (`stamp_ns,c_xx_m2,c_xy_m2,c_yy_m2`, header line).
/// Throws std::runtime_error naming the file and line.
std::vector<CovSample> read_cov_csv(const std::string& path);

/// NEES sums of the scored samples of `est` whose covariance row has the
/// same stamp (within 1 us: TUM stamps are printed to the ns, in seconds).
/// Rows whose covariance is not positive definite are counted in `singular`;
/// samples with no covariance row in `unmatched`.
struct NeesSum {
  std::size_t count = 0, singular = 0, unmatched = 0;
  double sum = 0.0;  // of e^T P^-1 e, 2 dof each
};
NeesSum nees_2d(const std::vector<TumPose>& gt, const std::vector<TumPose>& est, const std::vector<CovSample>& cov);

// ---- aggregation over the drops ---------------------------------------------

struct McConfig {
  std::string scenario;  // name, e.g. field_fr1
  std::string profile;   // default | paper
  std::string seed_set;  // "evaluation" | "tuning" (what the outputs say)
  std::vector<uint64_t> seeds;
  std::vector<std::string> idealisations;  // the scenario's `idealisations:`
  time::Ns window_ns = 500'000'000;        // availability window
  bool write_drop_reports = false;         // nr5g_report's summary.json and report.md into each drop's run_dir
};

/// One drop as the driver left it: <run_dir>/<scenario>/... (batch_runner
/// --out run_dir), its exit status (-1: never ran or unknown).
struct DropInput {
  uint64_t seed = 0;
  std::string run_dir;
  int exit_code = -1;
  double wall_s = -1;  // the drop's wall time when the driver recorded it, else < 0
};

struct DropEstimate {
  std::string name;
  std::size_t scored = 0;
  double rmse_m = 0.0;
  Availability avail;
  bool have_cov = false;
  NeesSum nees;
  /// The drop's radio-inertial PCRB over the estimate's scored stamps (its
  /// pcrb.csv; base-point estimates only), and RMSE / that bound.
  bool have_pcrb = false;
  double pcrb_rms_m = 0.0;
  double rmse_over_pcrb = 0.0;
};

struct DropResult {
  uint64_t seed = 0;
  int exit_code = -1;
  double wall_s = -1;
  std::vector<std::string> problems;  // empty: the drop is clean
  std::vector<DropEstimate> estimates;
  bool ok() const { return problems.empty(); }
};

struct EstimateMc {
  std::string name;       // file stem, e.g. localization
  std::string reference;  // ground_truth.tum | ground_truth_antenna.tum
  std::size_t drops = 0;  // drops that had it
  ErrorCdf cdf;           // pooled
  MeanStd rmse;           // per drop, across drops
  Availability avail;     // pooled
  MeanStd avail_per_drop;
  bool have_nees = false;  // every drop that had the estimate left its covariance
  NeesSum nees;            // pooled
  double anees = 0.0;      // nees.sum / nees.count / 2
  MeanStd anees_per_drop;
  double anees_lo = 0.0, anees_hi = 0.0;  // 95 % band if each drop's ANEES were chi^2(2)/2 (indicative)
  std::vector<double> sorted_errors;      // pooled, ascending (for the CDF plot)
  bool have_pcrb = false;                 // every drop that had the estimate left its pcrb.csv
  MeanStd pcrb_rms;                       // per drop PCRB RMS over the estimate's stamps, across drops
  MeanStd rmse_over_pcrb;                 // per drop RMSE / PCRB, across drops
};

struct McReport {
  McConfig config;
  std::vector<DropResult> drops;
  std::vector<EstimateMc> estimates;  // table order (report.hpp estimate_kinds, then the rest)
  std::vector<std::string> problems;  // every drop's problems, "seed N: ..."; empty: clean
  bool ok() const { return problems.empty() && !drops.empty(); }
};

/// Scores every drop (its health as nr5g_report assesses it, health.hpp) and
/// pools the statistics. A drop with a non-zero exit, no results, a failed
/// health check or an estimate missing that other drops have is a problem:
/// McReport::ok() is false and every output says so.
McReport evaluate_drops(const McConfig& cfg, const std::vector<DropInput>& drops);

/// summary.json (schema nr5g-sam/monte-carlo/1, docs/evaluation.md).
std::string mc_summary_json(const McReport& r);
/// report.md: the CDF table, the p90 beside the 3GPP Rel-17 targets, the drops.
std::string mc_report_markdown(const McReport& r);
/// cdf.csv for the plot: `estimate,quantile,error_m` at quantiles 0.001 ... 1
/// (nearest rank), per estimate.
std::string mc_cdf_csv(const McReport& r);
/// The lines `./nr5g eval` prints.
std::string mc_console(const McReport& r);

/// 3GPP Rel-17 positioning study targets (TR 38.857, horizontal, 90 % of
/// UEs): commercial 1 m, industrial IIoT 0.2 m.
inline constexpr double kRel17CommercialH90_m = 1.0;
inline constexpr double kRel17IiotH90_m = 0.2;

}  // namespace nr5g::eval::mc
