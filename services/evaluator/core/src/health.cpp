#include "nr5g/evaluator/health.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include <nlohmann/json.hpp>

#include "nr5g/evaluator/metrics.hpp"
#include "nr5g/evaluator/paper_reference.hpp"

namespace nr5g::eval {

const std::vector<ExpectedOutput>& expected_outputs() {
  using R = ExpectedOutput::Rate;
  static const std::vector<ExpectedOutput> outs{
      {"ue_fix", "nr5g/ue_fix", "ue_receiver", true, R::PrsEpoch},
      {"ue_pose", "nr5g/ue_pose", "pose_fusion", true, R::ImuSample},
      {"localization", "nr5g/localization", "factor_graph", true, R::ImuSample},
      // rem_mapper's RSSI position: optional (a stack may run without it), its rate is not checked.
      {"rssi_pose", "nr5g/rssi_pose", "rem_mapper", false, R::None},
  };
  return outs;
}

const std::vector<DegradedFlagRule>& degraded_flag_rules() {
  // No-radio coasting is expected through the scenario's outages (bound.csv
  // epochs without a HEB), so its allowance grows by their fraction. Add a
  // row here for a new degraded flag (and name its bit in kPoseFlagBits).
  static const std::vector<DegradedFlagRule> rules{
      {"initialising", "was initialising", 0.10, false},
      {"no_radio", "coasted without radio", 0.10, true},
  };
  return rules;
}

const char* kind_name(HealthCause::Kind k) {
  switch (k) {
    case HealthCause::Kind::Overload:
      return "overload";
    case HealthCause::Kind::Incomplete:
      return "incomplete";
    case HealthCause::Kind::Estimate:
      return "estimate";
  }
  return "?";
}

namespace {

/// The paper's method name for an estimate stem, "" when the paper has no row.
const char* paper_method(const std::string& stem) {
  if (stem == "ue_fix") return "5G Positioning";
  if (stem == "localization") return "NR5G-SAM";
  return "";
}

std::string pct(double fraction) {
  char b[32];
  // Whole percent, except below 1 % (0.4 %), so a failing fraction never prints as 0 %.
  if (fraction > 0 && fraction < 0.01)
    std::snprintf(b, sizeof b, "%.1f %%", 100.0 * fraction);
  else
    std::snprintf(b, sizeof b, "%.0f %%", 100.0 * fraction);
  return b;
}

std::string metres(double v) {
  char b[32];
  std::snprintf(b, sizeof b, v >= 10 ? "%.0f m" : "%.2g m", v);
  return b;
}

}  // namespace

double divergence_limit_m(const std::string& scenario, const std::string& stem, const HealthThresholds& t) {
  double limit = t.divergence_max_m;
  const std::string method = paper_method(stem);
  if (const auto* table = paper::table_for_scenario(scenario); table && !method.empty())
    for (const auto& row : table->rows)
      if (row.method == method)
        limit = std::min(limit, t.divergence_paper_factor * std::max(row.prior.rmse_m, row.post.rmse_m));
  return limit;
}

EstimateFacts estimate_facts(const std::string& stem, const std::vector<TumPose>& reference,
                             const std::vector<TumPose>& estimate, double limit_m) {
  EstimateFacts f;
  f.stem = stem;
  f.present = true;
  f.samples = estimate.size();
  f.limit_m = limit_m;
  for (const auto& e : estimate) {
    Eigen::Vector3d p;
    if (!interpolate(reference, e.stamp_ns, p)) continue;
    if (f.scored == 0) f.first_ns = e.stamp_ns;
    ++f.scored;
    const double d = (e.p - p).head<2>().norm();
    if (!std::isfinite(d) || d > limit_m) ++f.beyond;  // NaN compares false: count it explicitly
  }
  if (f.scored > 0)
    f.reference_since_first = static_cast<std::size_t>(
        reference.end() - std::lower_bound(reference.begin(), reference.end(), f.first_ns,
                                           [](const TumPose& a, time::Ns b) { return a.stamp_ns < b; }));
  return f;
}

RunHealth assess_run(const RunFacts& run, const HealthThresholds& t) {
  RunHealth h;
  h.checked = true;
  using K = HealthCause::Kind;
  auto cause = [&](K kind, std::string check, std::string subject, std::string text) {
    h.causes.push_back({kind, std::move(check), std::move(subject), std::move(text)});
  };
  auto find = [&](const std::string& stem) -> const EstimateFacts* {
    for (const auto& e : run.estimates)
      if (e.stem == stem) return &e;
    return nullptr;
  };

  // (a) streams.json: samples lost on the way to the evaluator.
  nlohmann::json streams;
  if (run.streams_json.empty()) {
    h.notes.push_back(
        "no streams.json (a batch run, or the evaluator did not finish): stream losses and pose "
        "flags not checked");
  } else {
    try {
      streams = nlohmann::json::parse(run.streams_json);
    } catch (const std::exception& e) {
      cause(K::Incomplete, "streams_malformed", "streams.json", std::string("streams.json is malformed: ") + e.what());
    }
  }
  const nlohmann::json* topics =
      streams.is_object() && streams.contains("topics") && streams["topics"].is_object() ? &streams["topics"] : nullptr;
  if (topics) {
    std::uint64_t lost = 0;
    std::string which;
    for (const auto& [name, s] : topics->items()) {
      // Only DDS topics: derived entries (imu->localization) pair samples, their gaps are not losses.
      if (name.rfind("nr5g/", 0) != 0 || !s.is_object()) continue;
      const auto gaps = s.value("seq_gaps", std::uint64_t{0});
      if (gaps > 0) {
        lost += gaps;
        which += (which.empty() ? "" : ", ") + name + " " + std::to_string(gaps);
      }
      const auto ooo = s.value("seq_out_of_order", std::uint64_t{0});
      if (ooo > 0)
        h.notes.push_back(name + ": " + std::to_string(ooo) +
                          " samples out of header.seq order (a writer restarted, or reordering)");
    }
    if (topics->contains("nr5g/ue_fix") && (*topics)["nr5g/ue_fix"].is_object()) {
      const auto& fx = (*topics)["nr5g/ue_fix"];
      if (fx.contains("behind_imu_s") && fx["behind_imu_s"].is_object()) {
        const double p50 = fx["behind_imu_s"].value("p50", 0.0);
        if (p50 > t.max_fix_behind_imu_s) {
          char b[200];
          std::snprintf(b, sizeof b,
                        "the radio fell behind: fixes reached the evaluator a median %.1f s of scenario time after "
                        "the IMU (over %.1f s the estimators drop them as too old)",
                        p50, t.max_fix_behind_imu_s);
          cause(K::Overload, "radio_behind", "nr5g/ue_fix", b);
        }
      }
    }
    if (lost > t.max_lost_samples)
      cause(
          K::Overload, "stream_loss", "streams",
          "DDS lost " + std::to_string(lost) + " samples on the way to the evaluator (header.seq gaps: " + which + ")");
  }

  // (a') samples DDS lost inside the stack (nr5g/status of the other
  // processes: PRS, ue_measurements, ... that the evaluator never sees).
  if (streams.is_object() && streams.contains("dds_lost") && streams["dds_lost"].is_object()) {
    std::uint64_t lost = 0;
    std::string which;
    for (const auto& [process, topics_lost] : streams["dds_lost"].items()) {
      if (!topics_lost.is_object()) continue;
      for (const auto& [topic, n] : topics_lost.items()) {
        const auto k = n.is_number_unsigned() ? n.get<std::uint64_t>() : std::uint64_t{0};
        if (k == 0) continue;
        lost += k;
        which += (which.empty() ? "" : ", ") + process + " " + topic + " " + std::to_string(k);
      }
    }
    if (lost > t.max_lost_samples)
      cause(K::Overload, "dds_loss", "processes",
            "DDS lost " + std::to_string(lost) + " samples inside the stack (" + which +
                "): a reader's queue overflowed while its process was busy");
  }

  // (a'') a stream reader that matched its writer after the start: the
  // messages before never reached it. Expected of a restarted process (the
  // launcher brought it back mid-run), a fault in a run that started clean.
  if (streams.is_object() && streams.contains("dds_joined_late") && streams["dds_joined_late"].is_object()) {
    std::set<std::string> restarted;
    if (streams.contains("restarted") && streams["restarted"].is_array())
      for (const auto& p : streams["restarted"])
        if (p.is_string()) restarted.insert(p.get<std::string>());
    std::string which, after_restart;
    for (const auto& [process, late] : streams["dds_joined_late"].items()) {
      if (!late.is_object()) continue;
      for (const auto& [topic, n] : late.items()) {
        const auto k = n.is_number_unsigned() ? n.get<std::uint64_t>() : std::uint64_t{0};
        if (k == 0) continue;
        auto& into = restarted.count(process) ? after_restart : which;
        into += (into.empty() ? "" : ", ") + process + " " + topic + " " + std::to_string(k);
      }
    }
    if (!after_restart.empty())
      h.notes.push_back("restarted processes joined their streams late (messages missed: " + after_restart + ")");
    if (!which.empty())
      cause(K::Incomplete, "joined_late", "processes",
            "a reader matched its writer after the start and missed its first messages (" + which +
                "): the stack started before every reader was connected");
  }

  // A run without streams.json ran in one process (batch_runner: every input
  // in stamp order, nothing can fall behind), so an output that is thin or
  // late there was held back by its estimator: an estimate problem, not an
  // overload. Over DDS it may be either.
  const bool in_process = run.streams_json.empty();
  const K thin_kind = in_process ? K::Estimate : K::Overload;
  auto fell_behind = [&](const char* producer, const char* what) {
    return std::string(producer) + (in_process ? " withheld its output (a batch run: nothing falls behind): "
                                               : std::string(" fell behind") + what + ": ");
  };

  // The outage fraction: PRS epochs without a HEB (no gNB transmitted).
  const double outage_fraction =
      run.have_bound && run.prs_epochs > 0
          ? static_cast<double>(run.prs_epochs - run.observable_epochs) / static_cast<double>(run.prs_epochs)
          : 0.0;

  // (b) every expected output present, at the rate the scenario implies.
  std::vector<HealthCause> missing;  // after the rate causes: a thin output is the more upstream finding
  for (const auto& out : expected_outputs()) {
    const EstimateFacts* e = find(out.stem);
    const std::string file = std::string(out.stem) + ".tum";
    if (e && e->unfinished && !e->present) {
      cause(K::Incomplete, "output_unfinished", out.stem,
            file + " was never finished (" + file + ".part left): the evaluator did not shut down cleanly");
      continue;
    }
    if (!e || !e->present || e->samples == 0) {
      if (out.required)
        missing.push_back(
            {K::Incomplete, "output_missing", out.stem, std::string(out.producer) + " published no " + out.stem});
      continue;
    }
    if (out.rate == ExpectedOutput::Rate::PrsEpoch) {
      if (!run.have_bound) {
        h.notes.push_back(std::string("no bound.csv: the rate of ") + out.stem + " was not checked");
        continue;
      }
      const std::size_t expected = run.observable_epochs;
      const std::size_t have = std::min(e->scored, expected);
      const std::size_t miss = expected - have;
      const double frac = expected ? static_cast<double>(miss) / static_cast<double>(expected) : 0.0;
      const std::string counts = std::to_string(miss) + " of " + std::to_string(expected) + " PRS epochs";
      if (expected > 0 && frac > t.max_missing_fix_fraction)
        cause(thin_kind, "output_rate", out.stem,
              fell_behind(out.producer, "") + pct(frac) + " of fixes missing (" + counts + ")");
      else if (miss > 0)
        h.notes.push_back(std::string(out.stem) + ": " + pct(frac) + " of fixes missing (" + counts + "), under the " +
                          pct(t.max_missing_fix_fraction) + " threshold");
    } else if (out.rate == ExpectedOutput::Rate::ImuSample && e->scored == 0) {
      cause(K::Incomplete, "output_missing", out.stem,
            std::string(out.producer) + " published " + std::to_string(e->samples) + " " + out.stem +
                " samples, none inside the ground truth's span");
    } else if (out.rate == ExpectedOutput::Rate::ImuSample) {
      // Started in time (initialisation takes seconds; the paper profile's smoother ~41 s) ...
      const double run_s = time::to_sec(run.ground_truth_last_ns - run.ground_truth_first_ns);
      const double start_s = time::to_sec(e->first_ns - run.ground_truth_first_ns);
      const double allowed_s = std::max(t.max_start_s, t.max_start_fraction * run_s);
      char when[96];
      std::snprintf(when, sizeof when, "t = %.1f s, %s into the run; allowed %.0f s", start_s,
                    pct(run_s > 0 ? start_s / run_s : 0.0).c_str(), allowed_s);
      if (start_s > allowed_s)
        cause(thin_kind, "output_late", out.stem,
              std::string(out.producer) + " initialised late" + (in_process ? " (a batch run: held back)" : "") +
                  ": the first " + out.stem + " sample at " + when);
      // ... and kept up from then on.
      const std::size_t expected = e->reference_since_first;
      const std::size_t have = std::min(e->scored, expected);
      const double cov = expected ? static_cast<double>(have) / static_cast<double>(expected) : 1.0;
      const std::string counts = std::to_string(have) + " of " + std::to_string(expected);
      if (cov < t.min_pose_coverage)
        cause(thin_kind, "output_rate", out.stem,
              fell_behind(out.producer, " or stopped") + out.stem + " covers " + pct(cov) +
                  " of the run after its first sample (" + counts + " ground-truth samples)");
    }
  }
  for (auto& c : missing) h.causes.push_back(std::move(c));

  // (c) the error beyond a sanity bound over a material fraction of the run.
  for (const auto& e : run.estimates) {
    if (!e.present || e.scored == 0) continue;
    const double frac = static_cast<double>(e.beyond) / static_cast<double>(e.scored);
    const std::string words = "2D error > " + metres(e.limit_m) + " over " + pct(frac) + " of the run (" +
                              std::to_string(e.beyond) + " of " + std::to_string(e.scored) + " samples)";
    if (frac > t.max_divergent_fraction)
      cause(K::Estimate, "diverged", e.stem, e.stem + " diverged: " + words);
    else if (e.beyond > 0)
      h.notes.push_back(e.stem + ": " + words + ", under the " + pct(t.max_divergent_fraction) + " threshold");
  }

  // (d) degraded pose flags, per rule.
  if (topics)
    for (const auto& out : expected_outputs()) {
      if (!topics->contains(out.topic)) continue;
      const auto& s = (*topics)[out.topic];
      if (!s.is_object() || !s.contains("flags") || !s["flags"].is_object()) continue;
      const double n = static_cast<double>(s.value("samples", std::uint64_t{0}));
      if (n <= 0) continue;
      for (const auto& rule : degraded_flag_rules()) {
        const auto k = s["flags"].value(rule.flag, std::uint64_t{0});
        if (k == 0) continue;
        const double frac = static_cast<double>(k) / n;
        const double allowed = rule.max_fraction + (rule.plus_outage_fraction ? outage_fraction : 0.0);
        const std::string words =
            std::string(out.stem) + " " + rule.words + " over " + pct(frac) + " of its samples (" + std::to_string(k) +
            " of " + std::to_string(static_cast<std::uint64_t>(n)) + ", flag " + rule.flag + "; allowed " +
            pct(allowed) + (rule.plus_outage_fraction ? ", with the scenario's outages" : "") + ")";
        if (frac > allowed)
          cause(K::Estimate, "pose_flags", out.stem, words);
        else
          h.notes.push_back(words);
      }
    }
  return h;
}

}  // namespace nr5g::eval
