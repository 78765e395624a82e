// Monte Carlo evaluation (monte_carlo.hpp, drop_seeds.hpp): the percentile
// method, mean ± std, availability and NEES against hand-computed values, the
// `seeds:` declaration's checks, the drop seed derivation, and the pooling of
// tiny synthetic drops (synthetic_run.hpp) including a failed drop.
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "nr5g/common/drop_seeds.hpp"
#include "nr5g/evaluator/monte_carlo.hpp"
#include "nr5g/evaluator/pcrb.hpp"
#include "synthetic_run.hpp"

namespace nr5g::eval {
namespace {

using mc::percentile_nearest_rank;
namespace fs = std::filesystem;

TEST(MonteCarloStats, NearestRankPercentilesOfOneToTen) {
  const std::vector<double> x{1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  // k = ceil(p/100 * 10): p50 -> 5, p67 -> ceil(6.7) = 7, p80 -> 8, p90 -> 9, p95 -> ceil(9.5) = 10.
  EXPECT_EQ(percentile_nearest_rank(x, 50), 5);
  EXPECT_EQ(percentile_nearest_rank(x, 67), 7);
  EXPECT_EQ(percentile_nearest_rank(x, 80), 8);
  EXPECT_EQ(percentile_nearest_rank(x, 90), 9);  // 0.9 * 10 is 9.000000000000002 in doubles: still rank 9
  EXPECT_EQ(percentile_nearest_rank(x, 95), 10);
  EXPECT_EQ(percentile_nearest_rank(x, 100), 10);
  EXPECT_EQ(percentile_nearest_rank(x, 0.1), 1);  // ceil(0.01) = 1
  EXPECT_THROW(percentile_nearest_rank(x, 0), std::invalid_argument);
  EXPECT_THROW(percentile_nearest_rank(x, 100.5), std::invalid_argument);
  EXPECT_THROW(percentile_nearest_rank({}, 50), std::invalid_argument);
}

TEST(MonteCarloStats, ErrorCdfSortsAndTakesEveryPercentile) {
  std::vector<double> e{0.4, 0.1, 0.3, 0.2};
  const auto c = mc::error_cdf(e);
  EXPECT_EQ(c.n, 4u);
  EXPECT_EQ(c.p50, 0.2);  // ceil(2) = 2
  EXPECT_EQ(c.p67, 0.3);  // ceil(2.68) = 3
  EXPECT_EQ(c.p80, 0.4);  // ceil(3.2) = 4
  EXPECT_EQ(c.p90, 0.4);
  EXPECT_EQ(c.p95, 0.4);
  EXPECT_EQ(c.max, 0.4);
  EXPECT_EQ(e, (std::vector<double>{0.1, 0.2, 0.3, 0.4}));
  std::vector<double> none;
  EXPECT_TRUE(std::isnan(mc::error_cdf(none).p90));
}

TEST(MonteCarloStats, MeanAndSampleStd) {
  const auto m = mc::mean_std({1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(m.mean, 2.5);
  EXPECT_NEAR(m.std, std::sqrt(5.0 / 3.0), 1e-12);  // divisor n - 1
  EXPECT_EQ(mc::mean_std({7}).std, 0.0);
  EXPECT_TRUE(std::isnan(mc::mean_std({}).mean));
}

std::vector<TumPose> track(const std::vector<double>& stamps_s, const Eigen::Vector3d& p = Eigen::Vector3d::Zero()) {
  std::vector<TumPose> t;
  for (double s : stamps_s) t.push_back({time::from_sec(s), p, Eigen::Quaterniond::Identity()});
  return t;
}

TEST(MonteCarloStats, AvailabilityCountsGridPointsWithARecentSample) {
  const auto gt = track({0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10});
  const auto est = track({2.0, 2.3, 5.9});
  const auto a = mc::availability(gt, est, time::from_sec(0.5));
  // t = 2: 2.0 is 0 s old; t = 3: 2.3 is 0.7 s old; t = 6: 5.9 is 0.1 s old; nothing else.
  EXPECT_EQ(a.grid, 11u);
  EXPECT_EQ(a.available, 2u);
  EXPECT_DOUBLE_EQ(a.fraction(), 2.0 / 11.0);
  EXPECT_EQ(mc::availability(gt, est, time::from_sec(1.0)).available, 3u);  // + t = 3 (0.7 s); t = 7 is 1.1 s
  EXPECT_TRUE(std::isnan(mc::availability({}, est, 1).fraction()));
}

TEST(MonteCarloStats, NeesOfKnownErrorsAndCovariances) {
  const auto gt = track({0, 10});
  auto est = track({2, 5, 8});
  est[0].p = {1, 2, 0};  // P = diag(1, 4): 1 + 1 = 2
  est[1].p = {3, 0, 0};  // singular P
  est[2].p = {0, 0, 0};  // no covariance row
  std::vector<mc::CovSample> cov(2);
  cov[0] = {time::from_sec(2) + 300, Eigen::Matrix2d(Eigen::Vector2d(1, 4).asDiagonal())};  // within 1 us
  cov[1] = {time::from_sec(5), Eigen::Matrix2d::Zero()};
  const auto n = mc::nees_2d(gt, est, cov);
  EXPECT_EQ(n.count, 1u);
  EXPECT_DOUBLE_EQ(n.sum, 2.0);
  EXPECT_EQ(n.singular, 1u);
  EXPECT_EQ(n.unmatched, 1u);
}

TEST(MonteCarloStats, CovCsvRoundTripAndErrors) {
  test::TempDir tmp("cov");
  const auto f = tmp.path / "x.cov.csv";
  std::ofstream(f) << "stamp_ns,c_xx_m2,c_xy_m2,c_yy_m2\n1000,0.5,0.1,2\n";
  const auto c = mc::read_cov_csv(f.string());
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].stamp_ns, 1000);
  EXPECT_EQ(c[0].cov(0, 1), 0.1);
  EXPECT_EQ(c[0].cov(1, 0), 0.1);
  EXPECT_EQ(c[0].cov(1, 1), 2.0);
  std::ofstream(f) << "stamp_ns,c_xx_m2,c_xy_m2,c_yy_m2\n1000,zero\n";
  EXPECT_THROW(mc::read_cov_csv(f.string()), std::runtime_error);
}

// ---- the `seeds:` declaration ----------------------------------------------------

Scenario scenario_from(const test::TempDir& tmp, const std::string& yaml) {
  const auto f = tmp.path / "s.yaml";
  std::ofstream(f) << "name: s\n" << yaml;
  return load_scenario(f.string(), "default");
}

std::string config_error(const test::TempDir& tmp, const std::string& yaml) {
  try {
    scenario_from(tmp, yaml);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SeedDeclaration, ParsesDisjointSetsAndIdealisations) {
  test::TempDir tmp("seeds");
  const Scenario s = scenario_from(tmp,
                                   "seeds: {tuning: [1, 2, 3], evaluation: [1001, 1002]}\n"
                                   "idealisations: [perfect clocks, flat terrain]\n");
  const SeedDeclaration d = seed_declaration(s);
  EXPECT_TRUE(d.declared());
  EXPECT_EQ(d.tuning, (std::vector<uint64_t>{1, 2, 3}));
  EXPECT_EQ(d.evaluation, (std::vector<uint64_t>{1001, 1002}));
  EXPECT_EQ(idealisations(s), (std::vector<std::string>{"perfect clocks", "flat terrain"}));
  const Scenario none = scenario_from(tmp, "");
  EXPECT_FALSE(seed_declaration(none).declared());
  EXPECT_TRUE(idealisations(none).empty());
}

TEST(SeedDeclaration, RejectsOverlapEmptyRepeatsFractionsAndUnknownKeys) {
  test::TempDir tmp("seeds_bad");
  auto has = [](const std::string& msg, const std::string& part) {
    return msg.find(part) != std::string::npos
               ? ::testing::AssertionSuccess()
               : ::testing::AssertionFailure() << "'" << msg << "' lacks '" << part << "'";
  };
  const std::string overlap = config_error(tmp, "seeds: {tuning: [1, 2], evaluation: [2, 3]}\n");
  EXPECT_TRUE(has(overlap, "seeds.evaluation"));
  EXPECT_TRUE(has(overlap, "seed 2"));
  EXPECT_TRUE(has(overlap, "disjoint"));
  EXPECT_TRUE(has(config_error(tmp, "seeds: {tuning: [], evaluation: [2]}\n"), "seeds.tuning"));
  EXPECT_TRUE(has(config_error(tmp, "seeds: {tuning: [1], evaluation: []}\n"), "seeds.evaluation"));
  EXPECT_TRUE(has(config_error(tmp, "seeds: {tuning: [1]}\n"), "seeds.evaluation"));  // required
  EXPECT_TRUE(has(config_error(tmp, "seeds: {tuning: [1, 1], evaluation: [2]}\n"), "listed twice"));
  EXPECT_TRUE(has(config_error(tmp, "seeds: {tuning: [1.5], evaluation: [2]}\n"), "whole number"));
  EXPECT_TRUE(has(config_error(tmp, "seeds: {tuning: [-1], evaluation: [2]}\n"), "seeds.tuning[0]"));
  EXPECT_TRUE(has(config_error(tmp, "seeds: {tuning: [1], evaluation: [2], extra: [3]}\n"), "seeds.extra"));
  EXPECT_TRUE(has(config_error(tmp, "idealisations: flat\n"), "idealisations"));
}

TEST(DropSeeds, DeterministicDistinctStreamsInRange) {
  const DropSeeds a = drop_seeds(1001), b = drop_seeds(1001), c = drop_seeds(1002);
  EXPECT_EQ(a.robot_sim, b.robot_sim);
  EXPECT_EQ(a.channel, b.channel);
  EXPECT_EQ(a.ue_receiver, b.ue_receiver);
  EXPECT_EQ(a.rem_mapper, b.rem_mapper);
  EXPECT_NE(a.robot_sim, c.robot_sim);
  EXPECT_NE(a.channel, c.channel);
  const std::vector<uint64_t> all{a.robot_sim, a.channel, a.ue_receiver, a.rem_mapper};
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_LE(all[i], uint64_t{1} << 62);  // every seed key's range
    for (std::size_t j = i + 1; j < all.size(); ++j) EXPECT_NE(all[i], all[j]);
  }
}

// ---- pooling drops ----------------------------------------------------------------

/// Two clean synthetic drops (paper_fr1 layout) whose `default/localization`
/// errors are known: drop 1 (0.1, 0) prior / (0, 0.3) post (synthetic_run.hpp),
/// covariance 0.01 I; drop 2 (0, 0.6) everywhere, covariance 0.36 I.
std::vector<mc::DropInput> two_drops(const test::TempDir& tmp) {
  std::vector<mc::DropInput> d;
  for (uint64_t seed : {1, 2}) {
    const auto run = tmp.path / ("seed-" + std::to_string(seed));
    test::make_synthetic_run(run);
    const auto pdir = run / "paper_fr1" / "default";
    if (seed == 2)
      test::write_track(pdir / "localization.tum", 5'000'000, [](time::Ns) { return Eigen::Vector3d(0, 0.6, 0); });
    std::ofstream cov(pdir / "localization.cov.csv");
    cov << "stamp_ns,c_xx_m2,c_xy_m2,c_yy_m2\n";
    const double v = seed == 1 ? 0.01 : 0.36;
    for (time::Ns t = 0; t <= test::kEndNs; t += 5'000'000) cov << t << "," << v << ",0," << v << "\n";
    d.push_back({seed, run.string(), 0, 12.5});
  }
  return d;
}

mc::McConfig config() {
  mc::McConfig c;
  c.scenario = "paper_fr1";
  c.profile = "default";
  c.seed_set = "evaluation";
  c.seeds = {1, 2};
  c.idealisations = {"synthetic"};
  return c;
}

TEST(MonteCarloDrops, PoolsTheErrorsAndSummarisesEachDrop) {
  test::TempDir tmp("mc");
  const auto rep = mc::evaluate_drops(config(), two_drops(tmp));
  ASSERT_TRUE(rep.ok()) << (rep.problems.empty() ? "" : rep.problems.front());
  const mc::EstimateMc* loc = nullptr;
  for (const auto& e : rep.estimates)
    if (e.name == "localization") loc = &e;
  ASSERT_NE(loc, nullptr);
  EXPECT_EQ(rep.estimates.front().name, "ue_fix");  // table order
  // Pooled: 1000 x 0.1 (t < 5 s), 1001 x 0.3, 2001 x 0.6; n = 4002.
  EXPECT_EQ(loc->cdf.n, 4002u);
  EXPECT_NEAR(loc->cdf.p50, 0.3, 1e-6);  // rank 2001: the last 0.3
  EXPECT_NEAR(loc->cdf.p67, 0.6, 1e-6);
  EXPECT_NEAR(loc->cdf.p90, 0.6, 1e-6);
  EXPECT_NEAR(loc->cdf.max, 0.6, 1e-6);
  const double rmse1 = std::sqrt((1000 * 0.01 + 1001 * 0.09) / 2001.0);
  EXPECT_EQ(loc->rmse.n, 2u);
  EXPECT_NEAR(loc->rmse.mean, (rmse1 + 0.6) / 2, 1e-6);
  EXPECT_NEAR(loc->rmse.std, std::fabs(0.6 - rmse1) / std::sqrt(2.0), 1e-6);  // sample std of two values
  EXPECT_EQ(loc->avail.grid, 2u * test::kGtSamples);
  EXPECT_EQ(loc->avail.available, 2u * test::kGtSamples);
  ASSERT_TRUE(loc->have_nees);
  // NEES: drop 1 prior 0.01/0.01 = 1, post 0.09/0.01 = 9; drop 2 0.36/0.36 = 1.
  EXPECT_EQ(loc->nees.count, 4002u);
  EXPECT_NEAR(loc->anees, (1000 * 1.0 + 1001 * 9.0 + 2001 * 1.0) / 4002.0 / 2.0, 1e-6);
  // ue_pose has no covariance file: no NEES rather than a made-up one.
  for (const auto& e : rep.estimates) {
    if (e.name == "ue_pose") {
      EXPECT_FALSE(e.have_nees);
    }
  }
  const auto j = nlohmann::json::parse(mc::mc_summary_json(rep));
  EXPECT_EQ(j["ok"], true);
  EXPECT_EQ(j["seed_set"], "evaluation");
  EXPECT_EQ(j["seeds"], nlohmann::json::array({1, 2}));
  EXPECT_EQ(j["idealisations"][0], "synthetic");
  EXPECT_NEAR(j["estimates"]["localization"]["cdf_m"]["p90"].get<double>(), 0.6, 1e-6);
  EXPECT_EQ(j["estimates"]["localization"]["rel17_h90"]["commercial"], "meets");
  EXPECT_EQ(j["estimates"]["localization"]["rel17_h90"]["iiot"], "misses (x3.0)");
  const std::string md = mc::mc_report_markdown(rep);
  EXPECT_NE(md.find("Rel-17"), std::string::npos);
  EXPECT_NE(md.find("- synthetic\n"), std::string::npos);  // the idealisations, printed
  EXPECT_NE(mc::mc_console(rep).find("  idealisation: synthetic\n"), std::string::npos);
  EXPECT_EQ(md.find("FAILED"), std::string::npos);
  EXPECT_EQ(md.find("TUNING"), std::string::npos);
  // cdf.csv: 1000 quantiles per estimate, the last is the maximum.
  const std::string csv = mc::mc_cdf_csv(rep);
  EXPECT_NE(csv.find("localization,1.000,0.6\n"), std::string::npos);
}

// Each drop's own pcrb.csv (its world's bound): RMSE / PCRB per drop, then
// mean ± std across drops; without one in every drop, no figure.
TEST(MonteCarloDrops, ScoresEachDropAgainstItsOwnPcrb) {
  test::TempDir tmp("mc_pcrb");
  auto drops = two_drops(tmp);
  {
    const auto rep = mc::evaluate_drops(config(), drops);
    for (const auto& e : rep.estimates) EXPECT_FALSE(e.have_pcrb) << e.name;
    EXPECT_EQ(mc::mc_report_markdown(rep).find("Against the radio-inertial PCRB"), std::string::npos);
  }
  // Drop 1: a bound of 0.1 m, drop 2: 0.3 m, over the whole run.
  for (std::size_t i = 0; i < drops.size(); ++i) {
    std::vector<PcrbSample> s;
    for (time::Ns t = 0; t <= test::kEndNs; t += 5'000'000) s.push_back({t, i == 0 ? 0.1 : 0.3, 0.1, 1e-3, 1e-3});
    write_pcrb_csv(drops[i].run_dir + "/paper_fr1/pcrb.csv", s);
  }
  const auto rep = mc::evaluate_drops(config(), drops);
  ASSERT_TRUE(rep.ok());
  const mc::EstimateMc* loc = nullptr;
  for (const auto& e : rep.estimates)
    if (e.name == "localization") loc = &e;
  ASSERT_NE(loc, nullptr);
  ASSERT_TRUE(loc->have_pcrb);
  const double rmse1 = std::sqrt((1000 * 0.01 + 1001 * 0.09) / 2001.0);
  const double r1 = rmse1 / 0.1, r2 = 0.6 / 0.3;
  EXPECT_NEAR(loc->pcrb_rms.mean, 0.2, 1e-3);
  EXPECT_NEAR(loc->rmse_over_pcrb.mean, (r1 + r2) / 2, 1e-2);
  EXPECT_NEAR(loc->rmse_over_pcrb.std, std::fabs(r1 - r2) / std::sqrt(2.0), 1e-2);
  const auto j = nlohmann::json::parse(mc::mc_summary_json(rep));
  EXPECT_NEAR(j["estimates"]["localization"]["pcrb"]["rmse_over_pcrb"]["mean"].get<double>(), (r1 + r2) / 2, 1e-2);
  EXPECT_TRUE(j["estimates"]["ue_fix"]["pcrb"].is_null());  // antenna fixes: scored against the HEB
  EXPECT_NE(mc::mc_report_markdown(rep).find("Against the radio-inertial PCRB"), std::string::npos);
}

TEST(MonteCarloDrops, AFailedOrMissingDropIsNeverAClean) {
  test::TempDir tmp("mc_fail");
  auto drops = two_drops(tmp);
  drops.push_back({3, (tmp.path / "seed-3").string(), 1, -1});  // exited 1, left nothing
  auto cfg = config();
  cfg.seeds = {1, 2, 3};
  const auto rep = mc::evaluate_drops(cfg, drops);
  EXPECT_FALSE(rep.ok());
  ASSERT_FALSE(rep.problems.empty());
  EXPECT_NE(rep.problems.front().find("seed 3: batch_runner exited 1"), std::string::npos);
  EXPECT_EQ(mc::mc_console(rep).rfind("FAILED", 0), 0u);  // the first word, before the table
  EXPECT_NE(mc::mc_report_markdown(rep).find("NOT a clean result"), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(mc::mc_summary_json(rep))["ok"], false);
}

TEST(MonteCarloDrops, ADropThatLostAnEstimateOrDivergedFails) {
  test::TempDir tmp("mc_lost");
  auto drops = two_drops(tmp);
  fs::remove(fs::path(drops[1].run_dir) / "paper_fr1" / "default" / "ue_pose.tum");
  // Drop 1's smoother drifts to a kilometre: the health check's divergence.
  test::write_track(fs::path(drops[0].run_dir) / "paper_fr1" / "default" / "localization.tum", 5'000'000,
                    [](time::Ns t) { return Eigen::Vector3d(0, 100.0 * time::to_sec(t), 0); });
  const auto rep = mc::evaluate_drops(config(), drops);
  EXPECT_FALSE(rep.ok());
  bool lost = false, diverged = false;
  for (const auto& p : rep.problems) {
    lost |= p.find("seed 2") != std::string::npos && p.find("ue_pose") != std::string::npos;
    diverged |= p.find("seed 1") != std::string::npos && p.find("FAILED [estimate]") != std::string::npos;
  }
  EXPECT_TRUE(lost);
  EXPECT_TRUE(diverged);
}

TEST(MonteCarloDrops, TuningSeedsAreLabelledSo) {
  test::TempDir tmp("mc_tune");
  auto cfg = config();
  cfg.seed_set = "tuning";
  const auto rep = mc::evaluate_drops(cfg, two_drops(tmp));
  EXPECT_NE(mc::mc_report_markdown(rep).find("TUNING SEEDS"), std::string::npos);
  EXPECT_NE(mc::mc_console(rep).find("TUNING SEEDS"), std::string::npos);
  EXPECT_TRUE(nlohmann::json::parse(mc::mc_summary_json(rep)).contains("warning"));
}

}  // namespace
}  // namespace nr5g::eval

// ---- nr5g_mc_report, the command ./nr5g eval runs after the drops -------------

namespace nr5g::eval {
namespace {

int run_command(const std::string& cmd, std::string* out) {
  std::FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out->append(buf, n);
  const int status = pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// The first two evaluation seeds paper_fr1 declares (config/scenarios), as
/// the driver leaves them: seed-<N>/ with its run, exit_code and wall_s.
void make_drops(const fs::path& dir) {
  for (const char* seed : {"1001", "1002"}) {
    const fs::path run = dir / (std::string("seed-") + seed);
    test::make_synthetic_run(run);
    std::ofstream(run / "exit_code") << "0\n";
    std::ofstream(run / "wall_s") << "1.5\n";
  }
}

TEST(MonteCarloCommand, ListsTheDeclaredSeeds) {
  std::string out;
  EXPECT_EQ(run_command(std::string(NR5G_MC_REPORT_BIN) + " --scenario paper_fr1 --seeds 2 --list-seeds", &out), 0);
  EXPECT_EQ(out, "1001\n1002\n");
  out.clear();
  EXPECT_EQ(
      run_command(std::string(NR5G_MC_REPORT_BIN) + " --scenario paper_fr1 --set tuning --seeds 1 --list-seeds", &out),
      0);
  EXPECT_EQ(out, "1\n");
  out.clear();
  EXPECT_EQ(run_command(std::string(NR5G_MC_REPORT_BIN) + " --scenario paper_fr1 --seeds 1000 --list-seeds", &out), 2);
}

TEST(MonteCarloCommand, WritesTheSummaryAndExitsThreeOnAFailedDrop) {
  test::TempDir tmp("mc_cmd");
  make_drops(tmp.path);
  const std::string cmd =
      std::string(NR5G_MC_REPORT_BIN) + " --scenario paper_fr1 --seeds 2 --dir " + tmp.path.string();
  std::string out;
  ASSERT_EQ(run_command(cmd, &out), 0) << out;
  EXPECT_NE(out.find("all 2 drops clean"), std::string::npos) << out;
  for (const char* f : {"summary.json", "report.md", "cdf.csv", "seed-1001/summary.json", "seed-1002/report.md"})
    EXPECT_TRUE(fs::exists(tmp.path / f)) << f;
  const auto j = nlohmann::json::parse(std::ifstream(tmp.path / "summary.json"));
  EXPECT_EQ(j["seeds"], nlohmann::json::array({1001, 1002}));
  EXPECT_EQ(j["drops"][1]["wall_s"], 1.5);
  // localization: (0.1, 0) prior, (0, 0.3) post in both drops.
  EXPECT_NEAR(j["estimates"]["localization"]["cdf_m"]["p90"].get<double>(), 0.3, 1e-6);
  // The second drop's batch_runner never finished: no clean table, exit 3.
  fs::remove(tmp.path / "seed-1002" / "exit_code");
  out.clear();
  EXPECT_EQ(run_command(cmd, &out), 3) << out;
  EXPECT_NE(out.find("FAILED seed 1002: batch_runner never finished"), std::string::npos) << out;
  EXPECT_EQ(out.find("all 2 drops clean"), std::string::npos) << out;
}

}  // namespace
}  // namespace nr5g::eval
