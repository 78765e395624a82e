// Run health (health.hpp, docs/evaluation.md "Run health"): the synthetic run
// (synthetic_run.hpp) is clean; each test breaks one thing the way a busy
// machine or a broken estimator does and checks the named cause, the FAILED
// cells and the exit status.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "nr5g/evaluator/health.hpp"
#include "nr5g/evaluator/report.hpp"
#include "synthetic_run.hpp"

using namespace nr5g::eval;
namespace fs = std::filesystem;
using nr5g::time::Ns;

namespace {

const ProfileResult& profile(const RunReport& rep, const std::string& name) {
  const auto* p = rep.profile(rep.scenarios.at(0), name);
  if (!p) throw std::runtime_error("no profile " + name);
  return *p;
}

std::vector<std::string> cause_texts(const RunHealth& h) {
  std::vector<std::string> v;
  for (const auto& c : h.causes) v.push_back(c.text);
  return v;
}

fs::path default_dir(const test::TempDir& tmp) { return tmp.path / "paper_fr1" / "default"; }

/// The synthetic run with default/streams.json changed by `edit`.
void edit_streams(const test::TempDir& tmp, const std::function<void(nlohmann::ordered_json&)>& edit) {
  auto j = test::clean_streams_json();
  edit(j);
  test::write_json(default_dir(tmp) / "streams.json", j);
}

}  // namespace

TEST(Health, CleanRunIsOkAndItsTablesAreUnchanged) {
  test::TempDir tmp("health_clean");
  test::make_synthetic_run(tmp.path);
  const auto rep = evaluate_run(tmp.path.string());
  ASSERT_EQ(rep.scenarios.size(), 1u);
  for (const auto& p : rep.scenarios[0].profiles) {
    SCOPED_TRACE(p.name);
    EXPECT_TRUE(p.health.checked);
    EXPECT_TRUE(p.health.ok()) << ::testing::PrintToString(cause_texts(p.health));
  }
  EXPECT_TRUE(rep.healthy());
  EXPECT_EQ(rep.exit_code(), 0);
  // The paper profile has no streams.json (a batch run): a note, not a failure.
  ASSERT_EQ(profile(rep, "paper").health.notes.size(), 1u);
  EXPECT_NE(profile(rep, "paper").health.notes[0].find("no streams.json"), std::string::npos);
  EXPECT_TRUE(profile(rep, "default").health.notes.empty())
      << ::testing::PrintToString(profile(rep, "default").health.notes);
  // The tables of a clean run are the tables of a run never assessed: no marker.
  RunReport unassessed = rep;
  for (auto& s : unassessed.scenarios)
    for (auto& p : s.profiles) p.health = RunHealth{};
  EXPECT_EQ(console_tables(rep), console_tables(unassessed));
  const std::string tables = console_tables(rep);
  EXPECT_EQ(tables.find("FAILED"), std::string::npos) << tables;
  EXPECT_NE(
      tables.find("| NR5G-SAM (`localization`) | 0.55 ± 0.47 | 0.5 ± 0 | 0.1 ± 0 | 0.52 ± 0.46 | 0.5 ± 0 | 0.3 ± 0 |"),
      std::string::npos)
      << tables;
  EXPECT_EQ(console_health(rep), "run health: ok (2 runs; 1 note in report.md)\n");
  const auto j = nlohmann::json::parse(summary_json(rep));
  EXPECT_TRUE(j["health"]["ok"].get<bool>());
  EXPECT_EQ(j["health"]["exit_code"], 0);
  EXPECT_EQ(j["health"]["runs"], 2);
  EXPECT_TRUE(j["health"]["failed"].empty());
  EXPECT_TRUE(j["scenarios"]["paper_fr1"]["profiles"]["default"]["health"]["ok"].get<bool>());
}

TEST(Health, MissingFixesFailWithTheCause) {
  test::TempDir tmp("health_fixes");
  test::make_synthetic_run(tmp.path);
  // ue_receiver fell behind after 1.8 s: 45 of the 250 observable epochs have a fix.
  test::write_track(
      default_dir(tmp) / "ue_fix.tum", 40'000'000, [](Ns) { return Eigen::Vector3d(0, 0.1, 1); },
      [](Ns t) { return t < 1'800'000'000; });
  const auto rep = evaluate_run(tmp.path.string());
  const auto& h = profile(rep, "default").health;
  ASSERT_EQ(h.causes.size(), 1u) << ::testing::PrintToString(cause_texts(h));
  EXPECT_EQ(h.causes[0].text, "ue_receiver fell behind: 82 % of fixes missing (205 of 250 PRS epochs)");
  EXPECT_EQ(h.causes[0].kind, HealthCause::Kind::Overload);
  EXPECT_EQ(h.causes[0].subject, "ue_fix");
  EXPECT_TRUE(profile(rep, "paper").health.ok());
  EXPECT_FALSE(rep.healthy());
  EXPECT_EQ(rep.exit_code(), kExitRunFailed);
  // The default column reads FAILED [1] in every row; the paper column keeps its numbers.
  const std::string tables = console_tables(rep);
  EXPECT_NE(tables.find("| NR5G-SAM (`localization`) | 0.55 ± 0.47 | 0.5 ± 0 | FAILED [1] | 0.52 ± 0.46 | 0.5 ± 0 | "
                        "FAILED [1] |"),
            std::string::npos)
      << tables;
  EXPECT_NE(tables.find("FAILED [1] `default` run: ue_receiver fell behind: 82 % of fixes missing"), std::string::npos)
      << tables;
  EXPECT_NE(console_health(rep).find(
                "  FAILED paper_fr1/default [overload]: ue_receiver fell behind: 82 % of fixes missing (205 of 250 "
                "PRS epochs)\n"),
            std::string::npos)
      << console_health(rep);
  const std::string md = report_markdown(rep);
  EXPECT_NE(md.find("| default (FAILED) | ue_fix | whole |"), std::string::npos) << md;
  EXPECT_NE(md.find("- `default`: **FAILED**"), std::string::npos) << md;
}

TEST(Health, FewMissingFixesAreANoteNotAFailure) {
  test::TempDir tmp("health_fewfixes");
  test::make_synthetic_run(tmp.path);
  // 10 epochs dropped, 9 of them observable (the kept fix at bound.csv's NaN epoch
  // counts): 4 %, under the 10 % threshold.
  test::write_track(
      default_dir(tmp) / "ue_fix.tum", 40'000'000, [](Ns) { return Eigen::Vector3d(0, 0.1, 1); },
      [](Ns t) { return t < 4'000'000'000 || t >= 4'400'000'000; });
  const auto rep = evaluate_run(tmp.path.string());
  const auto& h = profile(rep, "default").health;
  EXPECT_TRUE(h.ok()) << ::testing::PrintToString(cause_texts(h));
  ASSERT_EQ(h.notes.size(), 1u);
  EXPECT_EQ(h.notes[0], "ue_fix: 4 % of fixes missing (9 of 250 PRS epochs), under the 10 % threshold");
  EXPECT_EQ(rep.exit_code(), 0);
}

TEST(Health, MissingLocalizationFails) {
  test::TempDir tmp("health_noloc");
  test::make_synthetic_run(tmp.path);
  fs::remove(default_dir(tmp) / "localization.tum");
  edit_streams(tmp, [](auto& j) { j["topics"]["nr5g/localization"]["samples"] = 0; });
  const auto rep = evaluate_run(tmp.path.string());
  const auto& h = profile(rep, "default").health;
  ASSERT_EQ(h.causes.size(), 1u) << ::testing::PrintToString(cause_texts(h));
  EXPECT_EQ(h.causes[0].text, "factor_graph published no localization");
  EXPECT_EQ(h.causes[0].kind, HealthCause::Kind::Incomplete);
  EXPECT_EQ(rep.exit_code(), kExitRunFailed);
}

TEST(Health, LocalizationThatStopsEarlyFails) {
  test::TempDir tmp("health_thinloc");
  test::make_synthetic_run(tmp.path);
  test::write_track(
      default_dir(tmp) / "localization.tum", 5'000'000, [](Ns) { return Eigen::Vector3d(0.1, 0, 0); },
      [](Ns t) { return t < 4'000'000'000; });
  const auto rep = evaluate_run(tmp.path.string());
  const auto& h = profile(rep, "default").health;
  ASSERT_EQ(h.causes.size(), 1u) << ::testing::PrintToString(cause_texts(h));
  EXPECT_EQ(h.causes[0].text,
            "factor_graph fell behind or stopped: localization covers 40 % of the run after its first sample (800 "
            "of 2001 ground-truth samples)");
}

// The paper profile of the synthetic run has no streams.json: a batch run,
// where nothing can fall behind, so a thin output is its estimator's doing.
TEST(Health, AThinOutputOfABatchRunIsAnEstimateProblemNotAnOverload) {
  test::TempDir tmp("health_thin_batch");
  test::make_synthetic_run(tmp.path);
  test::write_track(
      tmp.path / "paper_fr1" / "paper" / "localization.tum", 5'000'000, [](Ns) { return Eigen::Vector3d(0.1, 0, 0); },
      [](Ns t) { return t < 4'000'000'000; });
  const auto rep = evaluate_run(tmp.path.string());
  const auto& h = profile(rep, "paper").health;
  ASSERT_EQ(h.causes.size(), 1u) << ::testing::PrintToString(cause_texts(h));
  EXPECT_EQ(h.causes[0].kind, HealthCause::Kind::Estimate);
  EXPECT_EQ(h.causes[0].check, "output_rate");
  EXPECT_EQ(h.causes[0].text,
            "factor_graph withheld its output (a batch run: nothing falls behind): localization covers 40 % of the "
            "run after its first sample (800 of 2001 ground-truth samples)");
  EXPECT_TRUE(profile(rep, "default").health.ok());  // the DDS profile is untouched
}

TEST(Health, ALateStartIsAllowedUpToAQuarterOfTheRunOrAMinute) {
  // In the 10 s synthetic run the allowance is 60 s: a start 4 s in is fine ...
  test::TempDir tmp("health_late");
  test::make_synthetic_run(tmp.path);
  test::write_track(
      default_dir(tmp) / "localization.tum", 5'000'000, [](Ns) { return Eigen::Vector3d(0.1, 0, 0); },
      [](Ns t) { return t >= 4'000'000'000; });
  const auto rep = evaluate_run(tmp.path.string());
  EXPECT_TRUE(profile(rep, "default").health.ok())
      << ::testing::PrintToString(cause_texts(profile(rep, "default").health));
  // ... and with a 2 s allowance it is not.
  HealthThresholds t;
  t.max_start_s = 2.0;
  RunFacts f;
  f.scenario = "paper_fr1";
  f.profile = "default";
  f.ground_truth_samples = test::kGtSamples;
  f.ground_truth_first_ns = 0;
  f.ground_truth_last_ns = test::kEndNs;
  f.streams_json = test::clean_streams_json().dump();  // a DDS run: late may mean behind
  for (const char* stem : {"ue_fix", "ue_pose"}) {
    EstimateFacts e;
    e.stem = stem;
    e.present = true;
    e.samples = e.scored = e.reference_since_first = test::kGtSamples;
    f.estimates.push_back(e);
  }
  EstimateFacts loc;
  loc.stem = "localization";
  loc.present = true;
  loc.samples = loc.scored = loc.reference_since_first = 1201;
  loc.first_ns = 4'000'000'000;
  f.estimates.push_back(loc);
  const auto h = assess_run(f, t);
  ASSERT_EQ(h.causes.size(), 1u) << ::testing::PrintToString(cause_texts(h));
  EXPECT_EQ(
      h.causes[0].text,
      "factor_graph initialised late: the first localization sample at t = 4.0 s, 40 % into the run; allowed 2 s");
  EXPECT_EQ(h.causes[0].check, "output_late");
  EXPECT_EQ(h.causes[0].kind, HealthCause::Kind::Overload);
  // The same in a batch run (no streams.json): the smoother held it back.
  f.streams_json.clear();
  const auto hb = assess_run(f, t);
  ASSERT_EQ(hb.causes.size(), 1u) << ::testing::PrintToString(cause_texts(hb));
  EXPECT_EQ(hb.causes[0].kind, HealthCause::Kind::Estimate);
  EXPECT_EQ(hb.causes[0].text,
            "factor_graph initialised late (a batch run: held back): the first localization sample at t = 4.0 s, 40 % "
            "into the run; allowed 2 s");
}

TEST(Health, EkfDriftingToKilometresIsDiverged) {
  test::TempDir tmp("health_drift");
  test::make_synthetic_run(tmp.path);
  // 20 m/s^2 of drift: 2 km after 10 s, beyond the 50 m bound from t = 1.58 s.
  auto drift = [](Ns t) {
    const double s = nr5g::time::to_sec(t);
    return Eigen::Vector3d(20.0 * s * s, 0, 0);
  };
  test::write_track(default_dir(tmp) / "ue_pose.tum", 5'000'000, drift);
  std::size_t beyond = 0;
  for (Ns t = 0; t <= test::kEndNs; t += 5'000'000) beyond += drift(t).x() > 50.0 ? 1 : 0;
  ASSERT_EQ(beyond, 1684u);
  const auto rep = evaluate_run(tmp.path.string());
  const auto& h = profile(rep, "default").health;
  ASSERT_EQ(h.causes.size(), 1u) << ::testing::PrintToString(cause_texts(h));
  EXPECT_EQ(h.causes[0].text, "ue_pose diverged: 2D error > 50 m over 84 % of the run (1684 of 2001 samples)");
  EXPECT_EQ(h.causes[0].kind, HealthCause::Kind::Estimate);
  EXPECT_EQ(rep.exit_code(), kExitRunFailed);
}

TEST(Health, DivergenceBoundIsTheSmallerOf50mAnd100xThePaper) {
  EXPECT_DOUBLE_EQ(divergence_limit_m("paper_fr1", "ue_fix"), 50.0);        // 100 x 0.91 m
  EXPECT_DOUBLE_EQ(divergence_limit_m("paper_fr2", "ue_fix"), 22.0);        // 100 x 0.22 m
  EXPECT_DOUBLE_EQ(divergence_limit_m("field_fr2", "localization"), 23.0);  // 100 x 0.23 m (prior)
  EXPECT_DOUBLE_EQ(divergence_limit_m("paper_fr2", "ue_pose"), 50.0);       // the paper has no EKF row
  EXPECT_DOUBLE_EQ(divergence_limit_m("smoke", "localization"), 50.0);      // no table
}

TEST(Health, ABriefSpikeOrANanIsCounted) {
  test::TempDir tmp("health_spike");
  test::make_synthetic_run(tmp.path);
  // 10 samples (0.5 %) 100 m off: a note. A NaN position counts as beyond the bound.
  test::write_track(default_dir(tmp) / "ue_pose.tum", 5'000'000, [](Ns t) {
    if (t == 5'000'000'000) return Eigen::Vector3d(std::nan(""), 0, 0);
    return t > 3'000'000'000 && t <= 3'045'000'000 ? Eigen::Vector3d(100, 0, 0) : Eigen::Vector3d(0, 0.2, 0);
  });
  const auto rep = evaluate_run(tmp.path.string());
  const auto& h = profile(rep, "default").health;
  EXPECT_TRUE(h.ok()) << ::testing::PrintToString(cause_texts(h));
  ASSERT_EQ(h.notes.size(), 1u);
  EXPECT_EQ(h.notes[0], "ue_pose: 2D error > 50 m over 0.5 % of the run (10 of 2001 samples), under the 1 % threshold");
}

TEST(Health, StreamLossesFail) {
  test::TempDir tmp("health_loss");
  test::make_synthetic_run(tmp.path);
  edit_streams(tmp, [](auto& j) {
    j["topics"]["nr5g/imu"]["seq_gaps"] = 3;
    j["topics"]["nr5g/ue_fix"]["seq_gaps"] = 2;
    // Derived pairs are not DDS streams: their gaps are not losses.
    j["topics"]["imu->localization"] = {{"samples", 10}, {"seq_gaps", 1000}};
  });
  const auto rep = evaluate_run(tmp.path.string());
  const auto& h = profile(rep, "default").health;
  ASSERT_EQ(h.causes.size(), 1u) << ::testing::PrintToString(cause_texts(h));
  EXPECT_EQ(h.causes[0].text,
            "DDS lost 5 samples on the way to the evaluator (header.seq gaps: nr5g/imu 3, nr5g/ue_fix 2)");
  EXPECT_EQ(h.causes[0].kind, HealthCause::Kind::Overload);
  EXPECT_EQ(rep.exit_code(), kExitRunFailed);
}

// Losses inside the stack (a reader of ue_receiver, say) never reach the
// evaluator's own streams: nr5g/status carries them into streams.json.
TEST(Health, LossesInsideTheStackFail) {
  test::TempDir tmp("health_dds_lost");
  test::make_synthetic_run(tmp.path);
  edit_streams(tmp, [](auto& j) {
    j["dds_lost"] = {{"ue_receiver", {{"nr5g/prs", 843}}}, {"pose_fusion", {{"nr5g/ue_fix", 0}}}};
  });
  const auto rep = evaluate_run(tmp.path.string());
  const auto& h = profile(rep, "default").health;
  ASSERT_EQ(h.causes.size(), 1u) << ::testing::PrintToString(cause_texts(h));
  EXPECT_EQ(h.causes[0].check, "dds_loss");
  EXPECT_EQ(h.causes[0].kind, HealthCause::Kind::Overload);
  EXPECT_NE(h.causes[0].text.find("DDS lost 843 samples inside the stack (ue_receiver nr5g/prs 843)"),
            std::string::npos)
      << h.causes[0].text;
  EXPECT_EQ(rep.exit_code(), kExitRunFailed);
}

// A reader that matched its writer after the start (the IMU batch robot_sim
// sent before factor_graph's reader was matched) fails a run; the same in a
// process that restarted is only a note.
TEST(Health, AReaderThatJoinedLateFailsUnlessItsProcessRestarted) {
  test::TempDir tmp("health_joined_late");
  test::make_synthetic_run(tmp.path);
  edit_streams(tmp, [](auto& j) {
    j["dds_joined_late"] = {{"factor_graph", {{"nr5g/imu", 1}}}, {"rem_mapper", {{"nr5g/localization", 310}}}};
    j["restarted"] = {"rem_mapper"};
  });
  const auto rep = evaluate_run(tmp.path.string());
  const auto& h = profile(rep, "default").health;
  ASSERT_EQ(h.causes.size(), 1u) << ::testing::PrintToString(cause_texts(h));
  EXPECT_EQ(h.causes[0].check, "joined_late");
  EXPECT_NE(h.causes[0].text.find("(factor_graph nr5g/imu 1)"), std::string::npos) << h.causes[0].text;
  EXPECT_EQ(h.causes[0].text.find("rem_mapper"), std::string::npos) << h.causes[0].text;
  EXPECT_EQ(rep.exit_code(), kExitRunFailed);
  const std::string notes = ::testing::PrintToString(h.notes);
  EXPECT_NE(notes.find("rem_mapper nr5g/localization 310"), std::string::npos) << notes;

  test::TempDir ok("health_joined_late_restart");
  test::make_synthetic_run(ok.path);
  edit_streams(ok, [](auto& j) {
    j["dds_joined_late"] = {{"rem_mapper", {{"nr5g/localization", 310}}}};
    j["restarted"] = {"rem_mapper"};
  });
  const auto rep2 = evaluate_run(ok.path.string());
  EXPECT_TRUE(profile(rep2, "default").health.causes.empty())
      << ::testing::PrintToString(cause_texts(profile(rep2, "default").health));
}

TEST(Health, FixesFarBehindTheImuAreAnOverload) {
  // A real-time run beyond the machine: the estimators may publish nothing
  // at all, and the lag of the fixes behind the IMU is what says why.
  for (const double p50 : {0.3, 1.4, 30.8}) {
    test::TempDir tmp("health_behind");
    test::make_synthetic_run(tmp.path);
    edit_streams(tmp, [&](auto& j) {
      j["topics"]["nr5g/ue_fix"]["behind_imu_s"] = {{"samples", 554}, {"p50", p50}, {"max", 55.9}};
    });
    const auto rep = evaluate_run(tmp.path.string());
    const auto& h = profile(rep, "default").health;
    if (p50 <= 1.5) {  // lockstep: up to the lead and an epoch
      EXPECT_TRUE(h.causes.empty()) << p50 << ": " << ::testing::PrintToString(cause_texts(h));
      continue;
    }
    ASSERT_EQ(h.causes.size(), 1u) << ::testing::PrintToString(cause_texts(h));
    EXPECT_EQ(h.causes[0].check, "radio_behind");
    EXPECT_EQ(h.causes[0].kind, HealthCause::Kind::Overload);
    EXPECT_NE(h.causes[0].text.find("median 30.8 s"), std::string::npos) << h.causes[0].text;
    EXPECT_EQ(rep.exit_code(), kExitRunFailed);
  }
}

TEST(Health, DegradedPoseFlagsFailOverAMaterialPartOfTheRun) {
  test::TempDir tmp("health_flags");
  test::make_synthetic_run(tmp.path);
  edit_streams(tmp, [](auto& j) {
    j["topics"]["nr5g/localization"]["flags"] = {{"any", 800}, {"no_radio", 800}, {"initialising", 0}};
    j["topics"]["nr5g/ue_pose"]["flags"] = {{"any", 20}, {"no_radio", 20}, {"initialising", 0}};
  });
  const auto rep = evaluate_run(tmp.path.string());
  const auto& h = profile(rep, "default").health;
  ASSERT_EQ(h.causes.size(), 1u) << ::testing::PrintToString(cause_texts(h));
  // The allowance: 10 % plus the outage epochs (1 of bound.csv's 251 has no HEB).
  EXPECT_EQ(h.causes[0].text,
            "localization coasted without radio over 40 % of its samples (800 of 2001, flag no_radio; allowed 10 %, "
            "with the scenario's outages)");
  ASSERT_EQ(h.notes.size(), 1u);
  EXPECT_NE(h.notes[0].find("ue_pose coasted without radio over 1.0 % of its samples"), std::string::npos)
      << h.notes[0];
}

TEST(Health, UnfinishedFilesFail) {
  test::TempDir tmp("health_part");
  test::make_synthetic_run(tmp.path);
  fs::rename(default_dir(tmp) / "ue_pose.tum", default_dir(tmp) / "ue_pose.tum.part");
  // A scenario whose ground truth was never closed is not scored, and fails the run.
  fs::create_directories(tmp.path / "paper_fr2");
  std::ofstream(tmp.path / "paper_fr2" / "ground_truth.tum.part") << "0 0 0 0 0 0 0 1\n";
  const auto rep = evaluate_run(tmp.path.string());
  const auto& h = profile(rep, "default").health;
  ASSERT_EQ(h.causes.size(), 1u) << ::testing::PrintToString(cause_texts(h));
  EXPECT_EQ(h.causes[0].text,
            "ue_pose.tum was never finished (ue_pose.tum.part left): the evaluator did not shut down cleanly");
  EXPECT_EQ(rep.unfinished_scenarios, std::vector<std::string>{"paper_fr2"});
  EXPECT_NE(console_health(rep).find("  FAILED paper_fr2 [incomplete]: ground_truth.tum was never finished"),
            std::string::npos);
  const auto j = nlohmann::json::parse(summary_json(rep));
  EXPECT_EQ(j["health"]["unfinished_scenarios"][0], "paper_fr2");
}

TEST(Health, SummaryJsonHasTheCauses) {
  test::TempDir tmp("health_summary");
  test::make_synthetic_run(tmp.path);
  fs::remove(default_dir(tmp) / "localization.tum");
  edit_streams(tmp, [](auto& j) { j["topics"]["nr5g/imu"]["seq_gaps"] = 7; });
  const auto j = nlohmann::json::parse(summary_json(evaluate_run(tmp.path.string())));
  EXPECT_FALSE(j["health"]["ok"].get<bool>());
  EXPECT_EQ(j["health"]["exit_code"], kExitRunFailed);
  ASSERT_EQ(j["health"]["failed"].size(), 1u);
  EXPECT_EQ(j["health"]["failed"][0]["run"], "paper_fr1/default");
  const auto& ph = j["scenarios"]["paper_fr1"]["profiles"]["default"]["health"];
  EXPECT_FALSE(ph["ok"].get<bool>());
  ASSERT_EQ(ph["causes"].size(), 2u);
  // Upstream first: the losses, then the missing output.
  EXPECT_EQ(ph["causes"][0]["check"], "stream_loss");
  EXPECT_EQ(ph["causes"][0]["kind"], "overload");
  EXPECT_EQ(ph["causes"][1]["text"], "factor_graph published no localization");
  EXPECT_EQ(ph["causes"][1]["kind"], "incomplete");
  EXPECT_TRUE(j["scenarios"]["paper_fr1"]["profiles"]["paper"]["health"]["ok"].get<bool>());
}

TEST(Health, AnOutputOutsideTheGroundTruthSpanIsMissing) {
  test::TempDir tmp("health_outside");
  test::make_synthetic_run(tmp.path);
  {
    TumWriter w((default_dir(tmp) / "ue_pose.tum").string());
    for (Ns t = 20'000'000'000; t < 21'000'000'000; t += 5'000'000)
      w.write({t, {0, 0, 0}, Eigen::Quaterniond::Identity()});
  }
  const auto rep = evaluate_run(tmp.path.string());
  const auto& h = profile(rep, "default").health;
  ASSERT_EQ(h.causes.size(), 1u) << ::testing::PrintToString(cause_texts(h));
  EXPECT_EQ(h.causes[0].text, "pose_fusion published 200 ue_pose samples, none inside the ground truth's span");
}
