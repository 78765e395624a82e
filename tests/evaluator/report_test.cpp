// summary.json / report.md / console tables of nr5g_report against a
// synthetic run with known errors (synthetic_run.hpp).
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "nr5g/common/drop_seeds.hpp"
#include "nr5g/common/scenario.hpp"
#include "nr5g/evaluator/bound.hpp"
#include "nr5g/evaluator/metrics.hpp"
#include "nr5g/evaluator/report.hpp"
#include "synthetic_run.hpp"

using namespace nr5g::eval;
using nr5g::eval::test::kSplitNs;
namespace fs = std::filesystem;

namespace {

nlohmann::json load_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

const EstimateResult* estimate(const ProfileResult* p, const std::string& name) {
  if (p)
    for (const auto& e : p->estimates)
      if (e.name == name) return &e;
  return nullptr;
}

/// Runs a command, returns its exit status and stdout.
int run_command(const std::string& cmd, std::string* out) {
  std::FILE* p = popen(cmd.c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out->append(buf, n);
  return pclose(p);
}

}  // namespace

TEST(Report, ConstantOffsetsGiveKnownRmse) {
  test::TempDir tmp("known");
  test::make_synthetic_run(tmp.path);
  const auto rep = evaluate_run(tmp.path.string());
  ASSERT_EQ(rep.scenarios.size(), 1u);
  const auto& s = rep.scenarios[0];
  ASSERT_TRUE(s.segments.known);
  EXPECT_EQ(s.segments.split_ns, kSplitNs);
  const auto* d = rep.profile(s, "default");
  const auto* p = rep.profile(s, "paper");
  ASSERT_NE(d, nullptr);
  ASSERT_NE(p, nullptr);
  // ue_fix is scored against the antenna track: only the 0.1 m y offset remains.
  ASSERT_EQ(d->estimates.front().name, "ue_fix");
  EXPECT_NEAR(d->estimates.front().whole.rmse_m, 0.1, 1e-6);
  EXPECT_NEAR(d->estimates.front().whole.std_m, 0.0, 1e-6);
  EXPECT_NEAR(d->estimates.front().whole.rate_hz, 25.0, 1e-6);
  EXPECT_EQ(d->estimates.front().reference, "ground_truth_antenna.tum");
  // Table order: ue_fix, ue_pose, localization.
  ASSERT_EQ(p->estimates.size(), 3u);
  EXPECT_EQ(p->estimates[1].name, "ue_pose");
  EXPECT_NEAR(p->estimates[1].whole.rmse_m, 0.4, 1e-6);
  const auto* loc = estimate(p, "localization");
  ASSERT_NE(loc, nullptr);
  EXPECT_NEAR(loc->whole.rmse_m, 0.5, 1e-6);
  EXPECT_NEAR(loc->whole.mean_x_m, 0.3, 1e-6);
  EXPECT_NEAR(loc->whole.mean_y_m, 0.4, 1e-6);
}

TEST(Report, PriorPostSplitAtSegmentsJson) {
  test::TempDir tmp("split");
  test::make_synthetic_run(tmp.path);
  const auto rep = evaluate_run(tmp.path.string());
  const auto& s = rep.scenarios[0];
  ASSERT_NE(estimate(rep.profile(s, "default"), "localization"), nullptr);
  const auto& loc = *estimate(rep.profile(s, "default"), "localization");
  EXPECT_NEAR(loc.prior.rmse_m, 0.1, 1e-6);
  EXPECT_NEAR(loc.post.rmse_m, 0.3, 1e-6);
  // 200 Hz over [0, 5) s and [5, 10] s.
  EXPECT_EQ(loc.prior.count, 1000u);
  EXPECT_EQ(loc.post.count, 1001u);
  EXPECT_EQ(loc.prior.t_last_ns, kSplitNs - 5'000'000);
  EXPECT_EQ(loc.post.t_first_ns, kSplitNs);
  EXPECT_EQ(loc.whole.count, loc.prior.count + loc.post.count);
  // The whole run mixes both: RMSE^2 = (1000 0.01 + 1001 0.09) / 2001.
  EXPECT_NEAR(loc.whole.rmse_m, std::sqrt((1000 * 0.01 + 1001 * 0.09) / 2001.0), 1e-6);
  // HEB: 0.01 prior, 0.02 post, the NaN epoch left out.
  EXPECT_NEAR(s.bound_prior.heb_rms_m, 0.01, 1e-12);
  EXPECT_NEAR(s.bound_post.heb_rms_m, 0.02, 1e-12);
  EXPECT_EQ(s.bound_prior.epochs + s.bound_post.epochs, 250u);
}

TEST(Report, NoSplitKnownLeavesSegmentsUnscored) {
  test::TempDir tmp("nosplit");
  test::make_synthetic_run(tmp.path, "synthetic_without_config", false);
  const auto rep = evaluate_run(tmp.path.string());
  ASSERT_FALSE(rep.scenarios[0].segments.known);
  const auto j = nlohmann::json::parse(summary_json(rep));
  const auto& loc = j["scenarios"]["synthetic_without_config"]["profiles"]["default"]["estimates"]["localization"];
  EXPECT_TRUE(loc["prior"].is_null());
  EXPECT_GT(loc["whole"]["rmse_m"].get<double>(), 0.1);
  EXPECT_NE(report_markdown(rep).find("no split known"), std::string::npos);
}

TEST(Report, SummaryJsonEqualsRecomputationFromTumFiles) {
  test::TempDir tmp("summary");
  test::make_synthetic_run(tmp.path);
  write_summary_json(evaluate_run(tmp.path.string()), (tmp.path / "summary.json").string());
  const auto j = load_json(tmp.path / "summary.json");
  EXPECT_EQ(j["schema"], "nr5g-sam/summary/1");
  const auto& sc = j["scenarios"]["paper_fr1"];
  const auto split = sc["segments"]["split_ns"].get<nr5g::time::Ns>();
  EXPECT_EQ(split, kSplitNs);
  EXPECT_DOUBLE_EQ(sc["segments"]["split_s"].get<double>(), 5.0);
  const fs::path sdir = tmp.path / "paper_fr1";
  const auto gt = read_tum((sdir / "ground_truth.tum").string());
  const auto gt_a = read_tum((sdir / "ground_truth_antenna.tum").string());
  int checked = 0;
  for (const auto& [profile, po] : sc["profiles"].items())
    for (const auto& [name, eo] : po["estimates"].items()) {
      // Recompute from the file the summary names, against the reference it names.
      const auto est = read_tum((sdir / eo["file"].get<std::string>()).string());
      const auto& ref = eo["reference"] == "ground_truth_antenna.tum" ? gt_a : gt;
      EXPECT_EQ(eo["samples"].get<std::size_t>(), est.size());
      const std::pair<const char*, Error2d> segs[] = {{"whole", error_2d(ref, est)},
                                                      {"prior", error_2d(ref, est, INT64_MIN, split - 1)},
                                                      {"post", error_2d(ref, est, split)}};
      for (const auto& [seg, e] : segs) {
        SCOPED_TRACE(profile + "/" + name + "/" + seg);
        const auto& x = eo[seg];
        EXPECT_EQ(x["count"].get<std::size_t>(), e.count);
        EXPECT_DOUBLE_EQ(x["rmse_m"].get<double>(), e.rmse_m);
        EXPECT_DOUBLE_EQ(x["mean_m"].get<double>(), e.mean_m);
        EXPECT_DOUBLE_EQ(x["std_m"].get<double>(), e.std_m);
        EXPECT_DOUBLE_EQ(x["max_m"].get<double>(), e.max_m);
        EXPECT_DOUBLE_EQ(x["rate_hz"].get<double>(), e.rate_hz);
        ++checked;
      }
    }
  EXPECT_EQ(checked, 18);  // default and paper: ue_fix, ue_pose, localization; x 3 segments
  const auto heb = read_heb((sdir / "bound.csv").string());
  EXPECT_DOUBLE_EQ(sc["bound"]["prior"]["heb_rms_m"].get<double>(), heb_rms(heb, INT64_MIN, split - 1).heb_rms_m);
  EXPECT_DOUBLE_EQ(sc["bound"]["post"]["heb_rms_m"].get<double>(), heb_rms(heb, split).heb_rms_m);
  EXPECT_NEAR(sc["profiles"]["default"]["estimates"]["localization"]["post"]["rmse_over_heb"].get<double>(), 15.0,
              1e-6);
}

TEST(Report, StreamsJsonIsMergedIntoSummary) {
  test::TempDir tmp("streams");
  test::make_synthetic_run(tmp.path);
  const auto rep = evaluate_run(tmp.path.string());
  const auto j = nlohmann::json::parse(summary_json(rep));
  const auto& st = j["scenarios"]["paper_fr1"]["profiles"]["default"]["streams"];
  ASSERT_TRUE(st.is_object());
  EXPECT_EQ(st["topics"]["nr5g/imu"]["seq_gaps"], 0);
  EXPECT_EQ(st["topics"]["nr5g/ue_pose"]["flags"]["no_radio"], 0);
  EXPECT_DOUBLE_EQ(st["topics"]["nr5g/localization"]["latency_ms"]["p99"].get<double>(), 4.5);
  EXPECT_TRUE(j["scenarios"]["paper_fr1"]["profiles"]["paper"]["streams"].is_null());
  const std::string md = report_markdown(rep);
  EXPECT_NE(md.find("| default | nr5g/imu | 2001 | 200.0 | 0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("1.25 / 4.50 / 9.75"), std::string::npos);
}

TEST(Report, MarkdownHasTheTableLayoutAndThePapersNumbers) {
  test::TempDir tmp("md");
  test::make_synthetic_run(tmp.path);
  const auto rep = evaluate_run(tmp.path.string());
  const std::string md = report_markdown(rep);
  EXPECT_NE(md.find("Table 1 layout (FR1)"), std::string::npos);
  EXPECT_NE(md.find("| method | prior: paper Table 1 | prior: ours `paper` | prior: ours `default` | post: paper "
                    "Table 1 | post: ours `paper` | post: ours `default` |"),
            std::string::npos)
      << md;
  // The paper's Table 1 rows next to ours: NR5G-SAM 0.55 +- 0.47 prior, 0.52 +- 0.46 post.
  EXPECT_NE(
      md.find("| NR5G-SAM (`localization`) | 0.55 ± 0.47 | 0.5 ± 0 | 0.1 ± 0 | 0.52 ± 0.46 | 0.5 ± 0 | 0.3 ± 0 |"),
      std::string::npos)
      << md;
  EXPECT_NE(md.find("| 5G positioning (`ue_fix`) | 0.90 ± 0.66 | 0.2 ± 0 | 0.1 ± 0 | 0.91 ± 0.65 |"),
            std::string::npos);
  EXPECT_NE(md.find("| EKF (`ue_pose`) | - | 0.4 ± 0 | 0.2 ± 0 | - | 0.4 ± 0 | 0.2 ± 0 |"), std::string::npos);
  EXPECT_NE(md.find("52.87 ± 106.84"), std::string::npos);
  EXPECT_NE(md.find("| HEB bound (RMS, `bound.csv`) | - | 0.01 | 0.01 | - | 0.02 | 0.02 |"), std::string::npos);
  EXPECT_NE(md.find("Eq. 18"), std::string::npos);
  // FR2 scenarios get Table 2.
  test::TempDir tmp2("md2");
  test::make_synthetic_run(tmp2.path, "paper_fr2");
  const std::string md2 = report_markdown(evaluate_run(tmp2.path.string()));
  EXPECT_NE(md2.find("Table 2 layout (FR2)"), std::string::npos);
  EXPECT_NE(md2.find("| NR5G-SAM (`localization`) | 0.23 ± 0.22 |"), std::string::npos);
}

TEST(Report, EveryTableStatesTheIdealisationsOfItsWorld) {
  // paper_fr1's `idealisations:` beside its table and in summary.json; a
  // scenario no file names says its idealisations are unknown.
  test::TempDir tmp("ideal");
  test::make_synthetic_run(tmp.path);
  const auto rep = evaluate_run(tmp.path.string());
  const std::string md = report_markdown(rep);
  const std::vector<std::string> stated = nr5g::idealisations(nr5g::load_scenario("paper_fr1", "default"));
  ASSERT_FALSE(stated.empty());
  EXPECT_NE(md.find("World idealisations (the scenario's `idealisations:`):\n- " + stated.front() + "\n"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("UE locked to network time"), std::string::npos);
  const auto j = nlohmann::json::parse(summary_json(rep));
  EXPECT_EQ(j["scenarios"]["paper_fr1"]["idealisations"].size(), stated.size());
  test::TempDir tmp2("ideal2");
  test::make_synthetic_run(tmp2.path, "no_such_scenario");
  const std::string md2 = report_markdown(evaluate_run(tmp2.path.string()));
  EXPECT_NE(md2.find("World: the scenario file was not found; its idealisations are unknown."), std::string::npos);
}

TEST(Report, CommandWritesSummaryAndReportAndPrintsTables) {
  test::TempDir tmp("cmd");
  test::make_synthetic_run(tmp.path);
  std::string out;
  ASSERT_EQ(run_command(std::string(NR5G_REPORT_BIN) + " " + tmp.path.string(), &out), 0) << out;
  EXPECT_NE(out.find("Table 1 layout"), std::string::npos) << out;
  EXPECT_NE(out.find("run health: ok (2 runs"), std::string::npos) << out;
  EXPECT_NE(out.find("0.55 ± 0.47"), std::string::npos);
  ASSERT_TRUE(fs::exists(tmp.path / "summary.json"));
  ASSERT_TRUE(fs::exists(tmp.path / "report.md"));
  EXPECT_FALSE(fs::exists(tmp.path / "summary.json.part"));
  EXPECT_NE(slurp(tmp.path / "report.md").find("0.52 ± 0.46"), std::string::npos);
  EXPECT_NO_THROW(load_json(tmp.path / "summary.json"));
}

TEST(Report, CommandExitsThreeAndPrintsTheCauseOfAFailedRun) {
  test::TempDir tmp("cmd_failed");
  test::make_synthetic_run(tmp.path);
  // factor_graph never initialised: no localization.tum.
  fs::remove(tmp.path / "paper_fr1" / "default" / "localization.tum");
  std::string out;
  const int status = run_command(std::string(NR5G_REPORT_BIN) + " " + tmp.path.string(), &out);
  ASSERT_TRUE(WIFEXITED(status)) << out;
  EXPECT_EQ(WEXITSTATUS(status), kExitRunFailed) << out;
  EXPECT_EQ(kExitRunFailed, 3);
  EXPECT_NE(out.find("run health: FAILED: 1 of 2 runs"), std::string::npos) << out;
  EXPECT_NE(out.find("  FAILED paper_fr1/default [incomplete]: factor_graph published no localization\n"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("| NR5G-SAM (`localization`) | 0.55 ± 0.47 | 0.5 ± 0 | FAILED [1] |"), std::string::npos) << out;
  // The report is still written, with the verdict.
  const auto j = load_json(tmp.path / "summary.json");
  EXPECT_FALSE(j["health"]["ok"].get<bool>());
  EXPECT_NE(slurp(tmp.path / "report.md").find("factor_graph published no localization"), std::string::npos);
}
