// nlos_evidence: the NLoS detector against the emulator's labels (docs/radio.md,
// "NLoS evidence"; figures in docs/results/2026-12-18-nlos-evidence.md). Not
// a test and not part of the pipeline: like the evaluator it sees both sides
// of the knowledge boundary. For each drop seed of the scenario's declared
// set it runs robot_sim's trajectory -> gnb_emulator's node -> ue_receiver's
// node in one process (what batch_runner and the DDS services run, without
// the fusion: the receiver's measurements do not depend on it), pairs each
// usable range with its observation's truth, and reports
//   - the detection and false-alarm rates of the detector at a set of score
//     thresholds (ROC points) and the area under the ROC, against truth.nlos
//     (any NLoS: stochastic, blocked or diffracted) and against the
//     stochastic-NLoS label truth.nlos_excess_s > 0 (the TDL-A links with
//     the log-normal first-path excess);
//   - the same area for each evidence feature alone;
//   - the range bias (estimate minus geometry, clock and sync) by label and flag;
//   - with --csv, one row per range (features, score, truth).
// --fit (tuning seeds only) fits the detector's logistic settings by
// Newton's method (IRLS) on the stochastic-NLoS label and prints them as
// the `ue_receiver.nlos.logistic` YAML.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <CLI/CLI.hpp>
#include <Eigen/Dense>

#include "nr5g/common/drop_seeds.hpp"
#include "nr5g/common/log.hpp"
#include "nr5g/common/scenario.hpp"
#include "nr5g/gnb_emulator/gnb_node.hpp"
#include "nr5g/pipeline/run_config.hpp"
#include "nr5g/radio/numerology.hpp"
#include "nr5g/robot_sim/sim_source.hpp"
#include "nr5g/ue_receiver/nlos_detector.hpp"
#include "nr5g/ue_receiver/receiver_node.hpp"

using namespace nr5g;

namespace {

struct Row {
  uint64_t seed = 0;
  int64_t epoch = 0;
  uint32_t gnb = 0;
  double snr_db = 0.0;       // the receiver's estimate (fitted paths over the residual)
  double true_snr_db = 0.0;  // truth.snr_out_db: the link budget's, all paths
  ue_receiver::NlosEvidence ev;
  double score = 0.0;
  bool flag = false;
  bool nlos = false;      // truth.nlos
  double excess_s = 0.0;  // truth.nlos_excess_s (> 0: stochastic NLoS)
  double bias_m = 0.0;    // c·ToA - (range + c·(sync + clock + TEG)): what NLoS (and noise) add
  bool stochastic() const { return excess_s > 0.0; }
};

constexpr int kF = ue_receiver::NlosDetectorConfig::kFeatures;
ue_receiver::NlosFeatures features(const Row& r) { return ue_receiver::nlos_features(r.ev, r.snr_db); }

struct RunCounts {
  uint64_t observations = 0, usable = 0, rejected = 0, unmatched = 0;
};

/// One drop: every usable range of the run with its truth.
std::vector<Row> run_drop(pipeline::RunConfig run, uint64_t drop_seed, bool plain, double duration_s,
                          RunCounts& counts) {
  if (!plain) {
    const DropSeeds d = drop_seeds(drop_seed);
    run.sim.seed = d.robot_sim;
    run.channel.seed = d.channel;
    run.rx.seed = d.ue_receiver;
  }
  const double limit_s = duration_s > 0.0 ? duration_s : run.scenario.duration_s;
  const time::Ns end_ns = limit_s > 0.0 ? time::from_sec(limit_s) : INT64_MAX;
  std::vector<Row> rows;
  std::map<std::pair<int64_t, uint32_t>, radio::PrsObservation::Truth> truth;  // (stamp, gNB)
  const double c = radio::kSpeedOfLight_mps;

  ue_receiver::ReceiverNode::Sink rx_sink;
  rx_sink.epoch = [&](const ue_receiver::ReceiverEpoch& e) {
    for (const ue_receiver::RangeResult& r : e.result.ranges) {
      const auto it = truth.find({r.stamp_ns, r.gnb_id});
      if (it == truth.end()) {
        ++counts.unmatched;
        continue;
      }
      if (r.reason != ue_receiver::RejectReason::None || !std::isfinite(r.nlos_score)) {
        ++counts.rejected;
        continue;
      }
      ++counts.usable;
      const radio::PrsObservation::Truth& t = it->second;
      Row row;
      row.seed = drop_seed;
      row.epoch = e.epoch_index;
      row.gnb = r.gnb_id;
      row.snr_db = r.snr_out_db;
      row.true_snr_db = t.snr_out_db;
      row.ev = r.evidence;
      row.score = r.nlos_score;
      row.flag = r.nlos_flag;
      row.nlos = t.nlos;
      row.excess_s = t.nlos_excess_s;
      row.bias_m = r.range_m - (t.range_m + c * (t.sync_error_s + t.ue_clock_s + t.teg_s));
      rows.push_back(row);
    }
    // Late samples never come back in an epoch: forget what is older than a second.
    truth.erase(truth.begin(), truth.lower_bound({e.stamp_ns - 1'000'000'000, 0}));
  };
  std::optional<ue_receiver::ReceiverNode> rx;
  gnb_emulator::GnbNode::Sink gnb_sink;
  gnb_sink.epoch = [&](const gnb_emulator::NetworkEpoch& e) {
    for (const radio::PrsObservation& o : e.observations) {
      ++counts.observations;
      truth[{o.stamp_ns, o.gnb_id}] = o.truth;
      rx->prs(o);
    }
    rx->close_through(e.pose.epoch_index);
  };
  gnb_emulator::GnbNode gnb(run.radio, run.cells, run.channel, run.scenario.p_AinB, gnb_sink);
  rx.emplace(run.radio, run.rx, run.epoch_ns(), run.tdoa(), rx_sink);
  for (const auto& cell : gnb.cells()) rx->cell(cell, static_cast<uint32_t>(gnb.cells().size()));
  auto source = sim::make_sim_source(run.sim);
  while (auto ev = source->next()) {
    if (sim::stamp_of(*ev) > end_ns) break;
    if (const auto* s = std::get_if<sim::TruthSample>(&*ev)) gnb.ground_truth({s->stamp_ns, s->p_BinW, s->q_BtoW});
  }
  rx->flush();
  return rows;
}

/// Area under the ROC of `x` as a detector of `label` (larger x: more
/// likely positive), ties counted half (the Mann-Whitney statistic).
double auc(const std::vector<double>& x, const std::vector<bool>& label) {
  std::vector<std::size_t> idx(x.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  double rank_sum = 0.0, n_pos = 0.0;
  for (std::size_t i = 0; i < idx.size();) {
    std::size_t j = i;
    while (j < idx.size() && x[idx[j]] == x[idx[i]]) ++j;
    const double mid_rank = 0.5 * static_cast<double>(i + 1 + j);  // ranks i+1 .. j
    for (std::size_t k = i; k < j; ++k)
      if (label[idx[k]]) {
        rank_sum += mid_rank;
        n_pos += 1.0;
      }
    i = j;
  }
  const double n_neg = static_cast<double>(x.size()) - n_pos;
  if (n_pos == 0.0 || n_neg == 0.0) return std::numeric_limits<double>::quiet_NaN();
  return (rank_sum - n_pos * (n_pos + 1.0) / 2.0) / (n_pos * n_neg);
}

struct Rates {
  double pd = 0.0, pfa = 0.0;
  uint64_t pos = 0, neg = 0;
};
Rates rates(const std::vector<Row>& rows, double threshold, bool stochastic_label) {
  Rates r;
  uint64_t tp = 0, fp = 0;
  for (const Row& w : rows) {
    const bool y = stochastic_label ? w.stochastic() : w.nlos;
    const bool hit = w.score >= threshold;
    if (y) {
      ++r.pos;
      tp += hit;
    } else {
      ++r.neg;
      fp += hit;
    }
  }
  r.pd = r.pos ? static_cast<double>(tp) / static_cast<double>(r.pos) : std::numeric_limits<double>::quiet_NaN();
  r.pfa = r.neg ? static_cast<double>(fp) / static_cast<double>(r.neg) : std::numeric_limits<double>::quiet_NaN();
  return r;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

void report(const std::vector<Row>& rows, const std::vector<uint64_t>& seeds, double flag_threshold) {
  const char* names[] = {"truth.nlos (any NLoS)", "truth.nlos_excess_s > 0 (stochastic NLoS)"};
  std::vector<double> score(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) score[i] = rows[i].score;
  for (int lab = 0; lab < 2; ++lab) {
    std::vector<bool> y(rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) y[i] = lab ? rows[i].stochastic() : rows[i].nlos;
    const Rates base = rates(rows, 2.0, lab == 1);
    std::printf("\nlabel %s: %llu NLoS, %llu LoS ranges (NLoS fraction %.3f)\n", names[lab],
                static_cast<unsigned long long>(base.pos), static_cast<unsigned long long>(base.neg),
                static_cast<double>(base.pos) / static_cast<double>(base.pos + base.neg));
    std::printf("  detector AUC %.3f\n", auc(score, y));
    std::printf("  ROC points: threshold  detection  false alarm\n");
    std::vector<double> thresholds = {0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95};
    if (std::find(thresholds.begin(), thresholds.end(), flag_threshold) == thresholds.end())
      thresholds.push_back(flag_threshold);
    std::sort(thresholds.begin(), thresholds.end());
    for (double t : thresholds) {
      const Rates r = rates(rows, t, lab == 1);
      std::printf("    %5.2f%s  %9.3f  %11.3f\n", t, t == flag_threshold ? "*" : " ", r.pd, r.pfa);
    }
    // Per drop at the flag threshold: the spread the figure has over worlds.
    double s_pd = 0, s_pd2 = 0, s_fa = 0, s_fa2 = 0;
    int n = 0;
    for (uint64_t s : seeds) {
      std::vector<Row> one;
      for (const Row& w : rows)
        if (w.seed == s) one.push_back(w);
      const Rates r = rates(one, flag_threshold, lab == 1);
      if (!std::isfinite(r.pd) || !std::isfinite(r.pfa)) continue;
      s_pd += r.pd;
      s_pd2 += r.pd * r.pd;
      s_fa += r.pfa;
      s_fa2 += r.pfa * r.pfa;
      ++n;
    }
    if (n > 1) {
      const auto sd = [n](double s1, double s2) { return std::sqrt(std::max(0.0, (s2 - s1 * s1 / n) / (n - 1))); };
      std::printf("  per drop at %.2f (%d drops): detection %.3f ± %.3f, false alarm %.3f ± %.3f (mean ± std)\n",
                  flag_threshold, n, s_pd / n, sd(s_pd, s_pd2), s_fa / n, sd(s_fa, s_fa2));
    }
    // Each feature alone, oriented as NLoS is expected to move it: a weaker
    // first path, a later strongest one, a wider spread, a flatter CIR, a
    // lower SNR.
    const double sign[] = {-1.0, 1.0, 1.0, -1.0, -1.0};
    std::printf("  each feature alone, AUC (NLoS: low f1, high f2, f3, low f4, f5):");
    for (int f = 0; f < kF; ++f) {
      std::vector<double> x(rows.size());
      for (std::size_t i = 0; i < rows.size(); ++i) x[i] = sign[f] * features(rows[i]).f[f];
      std::printf(" %s %.3f", ue_receiver::kNlosFeatureNames[f], auc(x, y));
    }
    std::printf("\n");
  }
  // Range bias by class and flag: what a smoother that trusts the flag gets.
  std::printf("\nrange bias (c·ToA - geometry - c·(sync + clock + TEG)), m: median [mean] (count)\n");
  for (int cls = 0; cls < 3; ++cls) {
    const char* cname[] = {"LoS (truth.nlos false)", "stochastic NLoS", "other NLoS (blocked/diffracted)"};
    for (int fl = 0; fl < 2; ++fl) {
      std::vector<double> b;
      for (const Row& w : rows) {
        const int k = w.stochastic() ? 1 : (w.nlos ? 2 : 0);
        if (k == cls && w.flag == (fl == 1)) b.push_back(w.bias_m);
      }
      const double mean = b.empty() ? std::numeric_limits<double>::quiet_NaN()
                                    : std::accumulate(b.begin(), b.end(), 0.0) / static_cast<double>(b.size());
      std::printf("  %-32s %-9s %7.2f [%7.2f] (%zu)\n", cname[cls], fl ? "flagged" : "unflagged", median(b), mean,
                  b.size());
    }
  }
}

/// Logistic regression on the stochastic-NLoS label over the features
/// `use` (indices into f1..f5; the others keep weight 0), Newton's method on
/// the mean log-loss (IRLS) of standardised features plus a small ridge on
/// the weights; the result in the features' own units.
ue_receiver::NlosDetectorConfig fit(const std::vector<Row>& rows, const std::vector<int>& use, double ridge) {
  const auto d = static_cast<Eigen::Index>(use.size());
  const auto n = static_cast<Eigen::Index>(rows.size());
  Eigen::MatrixXd x(n, d + 1);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto f = features(rows[static_cast<std::size_t>(i)]);
    x(i, 0) = 1.0;
    for (Eigen::Index j = 0; j < d; ++j) x(i, j + 1) = f.f[use[static_cast<std::size_t>(j)]];
    y(i) = rows[static_cast<std::size_t>(i)].stochastic() ? 1.0 : 0.0;
  }
  Eigen::VectorXd mu = Eigen::VectorXd::Zero(d + 1), sd = Eigen::VectorXd::Ones(d + 1);
  for (Eigen::Index j = 1; j <= d; ++j) {
    mu(j) = x.col(j).mean();
    sd(j) = std::sqrt((x.col(j).array() - mu(j)).square().mean());
    if (!(sd(j) > 1e-12))
      throw std::runtime_error(std::string("feature ") + ue_receiver::kNlosFeatureNames[use[j - 1]] +
                               " is constant on these ranges");
    x.col(j) = (x.col(j).array() - mu(j)) / sd(j);
  }
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(d + 1);
  const double m = static_cast<double>(n);
  for (int it = 0; it < 50; ++it) {
    const Eigen::VectorXd z = x * beta;
    const Eigen::VectorXd p = (1.0 / (1.0 + (-z.array()).exp())).matrix();
    const Eigen::VectorXd wgt = (p.array() * (1.0 - p.array())).matrix();
    Eigen::VectorXd grad = x.transpose() * (p - y) / m;
    Eigen::MatrixXd hess = x.transpose() * wgt.asDiagonal() * x / m;
    for (Eigen::Index j = 1; j <= d; ++j) {
      grad(j) += ridge * beta(j);
      hess(j, j) += ridge;
    }
    const Eigen::VectorXd step = hess.ldlt().solve(grad);
    beta -= step;
    if (step.norm() < 1e-10) break;
  }
  ue_receiver::NlosDetectorConfig c;
  c.intercept = beta(0);
  for (Eigen::Index j = 0; j < d; ++j) {
    const double w = beta(j + 1) / sd(j + 1);
    c.weights[use[static_cast<std::size_t>(j)]] = w;
    c.intercept -= w * mu(j + 1);
  }
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("NLoS evidence: the receiver's NLoS detector against the emulator's labels", "nlos_evidence");
  std::string scenario = "rma_fr1", profile = "default", set = "evaluation", csv;
  int n_seeds = 0, skip = 0, holdout = 0;
  double duration_s = 0.0;
  bool do_fit = false;
  double ridge = 1e-4;
  std::vector<std::string> fit_features(ue_receiver::kNlosFeatureNames, ue_receiver::kNlosFeatureNames + kF);
  app.add_option("--scenario,-s", scenario, "scenario name or path")->capture_default_str();
  app.add_option("--profile,-p", profile, "profile")->capture_default_str();
  app.add_option("--set", set, "the scenario's seed set: evaluation or tuning")
      ->check(CLI::IsMember({"evaluation", "tuning"}))
      ->capture_default_str();
  app.add_option("--seeds", n_seeds, "the first N seeds of the set (default: all it declares)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--skip", skip, "leave out the first N seeds of the set (a held-out part of it)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--duration", duration_s, "scenario time per drop, s (default: the scenario's duration_s)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--csv", csv, "also write one row per usable range (features, score, truth) to FILE");
  app.add_flag("--fit", do_fit,
               "fit the detector's logistic settings on these ranges (stochastic-NLoS label) and print them; "
               "only with --set tuning");
  app.add_option("--fit-features", fit_features, "the features --fit uses (default: all; the others get weight 0)")
      ->delimiter(',');
  app.add_option("--holdout", holdout, "with --fit: fit on all but the last K drops, report on those K")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--ridge", ridge, "ridge on the standardised weights in --fit")->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);
  log::init("nlos_evidence");
  try {
    if (do_fit && set != "tuning") throw std::invalid_argument("--fit chooses settings: only on --set tuning");
    const pipeline::RunConfig run = pipeline::load_run_config(scenario, profile);
    if (run.rx.toa.method != ue_receiver::ToaMethod::FirstPathSubsample)
      throw std::invalid_argument("the NLoS evidence needs ue_receiver.toa.method first_path (profile " + profile +
                                  ")");
    if (run.channel.mode != gnb_emulator::EmulationMode::Waveform)
      throw std::invalid_argument("the NLoS evidence needs channel.mode waveform (the delay profile)");
    const SeedDeclaration decl = seed_declaration(run.scenario);
    if (!decl.declared()) throw std::invalid_argument(run.scenario.name + " declares no seeds:");
    std::vector<uint64_t> seeds = set == "tuning" ? decl.tuning : decl.evaluation;
    if (static_cast<std::size_t>(skip) >= seeds.size())
      throw std::invalid_argument("--skip " + std::to_string(skip) + ": the " + set + " set has " +
                                  std::to_string(seeds.size()));
    seeds.erase(seeds.begin(), seeds.begin() + skip);
    if (n_seeds > 0) {
      if (static_cast<std::size_t>(n_seeds) > seeds.size())
        throw std::invalid_argument("--seeds " + std::to_string(n_seeds) + ": the " + set + " set has " +
                                    std::to_string(seeds.size()));
      seeds.resize(static_cast<std::size_t>(n_seeds));
    }
    std::printf("%s / %s, %s seeds:", run.scenario.name.c_str(), profile.c_str(), set.c_str());
    for (uint64_t s : seeds) std::printf(" %llu", static_cast<unsigned long long>(s));
    std::printf("\n");
    std::vector<Row> rows;
    RunCounts counts;
    for (uint64_t s : seeds) {
      const auto t0 = time::steady_now_ns();
      std::vector<Row> one = run_drop(run, s, false, duration_s, counts);
      std::printf("  drop %llu: %zu usable ranges in %.1f s\n", static_cast<unsigned long long>(s), one.size(),
                  time::to_sec(time::steady_now_ns() - t0));
      std::fflush(stdout);
      rows.insert(rows.end(), one.begin(), one.end());
    }
    std::printf("%llu observations, %llu usable ranges with evidence, %llu rejected (not scored), %llu unmatched\n",
                static_cast<unsigned long long>(counts.observations), static_cast<unsigned long long>(counts.usable),
                static_cast<unsigned long long>(counts.rejected), static_cast<unsigned long long>(counts.unmatched));
    if (rows.empty()) throw std::runtime_error("no usable range");
    if (!csv.empty()) {
      std::FILE* f = std::fopen(csv.c_str(), "w");
      if (!f) throw std::runtime_error("cannot write " + csv);
      std::fputs(
          "seed,epoch,gnb_id,snr_out_db,first_path_rel_db,strongest_delay_ns,rms_delay_spread_ns,cir_kurtosis,"
          "nlos_score,nlos_flag,truth_nlos,truth_nlos_excess_ns,truth_snr_out_db,range_bias_m\n",
          f);
      for (const Row& w : rows)
        std::fprintf(f, "%llu,%lld,%u,%.3f,%.3f,%.3f,%.3f,%.4g,%.4f,%d,%d,%.3f,%.3f,%.3f\n",
                     static_cast<unsigned long long>(w.seed), static_cast<long long>(w.epoch), w.gnb, w.snr_db,
                     w.ev.first_path_rel_db, 1e9 * w.ev.strongest_delay_s, 1e9 * w.ev.rms_delay_spread_s, w.ev.kurtosis,
                     w.score, w.flag ? 1 : 0, w.nlos ? 1 : 0, 1e9 * w.excess_s, w.true_snr_db, w.bias_m);
      if (std::fclose(f) != 0) throw std::runtime_error("cannot write " + csv);
      std::printf("per-range rows: %s\n", csv.c_str());
    }
    if (do_fit) {
      std::vector<int> use;
      for (const std::string& name : fit_features) {
        const auto* it = std::find_if(ue_receiver::kNlosFeatureNames, ue_receiver::kNlosFeatureNames + kF,
                                      [&](const char* f) { return name == f; });
        if (it == ue_receiver::kNlosFeatureNames + kF)
          throw std::invalid_argument("--fit-features: no feature " + name);
        use.push_back(static_cast<int>(it - ue_receiver::kNlosFeatureNames));
      }
      // --holdout K: fit on the drops before the last K, report on those K.
      if (static_cast<std::size_t>(holdout) >= seeds.size())
        throw std::invalid_argument("--holdout " + std::to_string(holdout) + " leaves no drop to fit on");
      const std::vector<uint64_t> held(seeds.end() - holdout, seeds.end());
      std::vector<Row> train, test;
      for (const Row& w : rows) (std::find(held.begin(), held.end(), w.seed) != held.end() ? test : train).push_back(w);
      const ue_receiver::NlosDetectorConfig c = fit(train, use, ridge);
      std::printf("\nfitted on %zu ranges of the tuning seeds (stochastic-NLoS label, ridge %g):\n", train.size(),
                  ridge);
      std::printf("ue_receiver: {nlos: {logistic: {intercept: %.5g", c.intercept);
      for (int j = 0; j < kF; ++j) std::printf(", %s: %.5g", ue_receiver::kNlosFeatureNames[j], c.weights[j]);
      std::printf("}}}\n");
      for (std::vector<Row>* set_rows : {&rows, &test})
        for (Row& w : *set_rows) {
          w.score = ue_receiver::nlos_score(w.ev, w.snr_db, c);
          w.flag = w.score >= run.rx.nlos.flag_threshold;
        }
      if (holdout > 0) {
        rows = test;
        seeds = held;
        std::printf("(the figures below are the fitted detector's on the %d held-out tuning drops)\n", holdout);
      } else {
        std::printf("(the figures below are the fitted detector's on its own tuning ranges)\n");
      }
    }
    report(rows, seeds, run.rx.nlos.flag_threshold);
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "configuration error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
