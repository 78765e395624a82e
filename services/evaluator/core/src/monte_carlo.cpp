#include "nr5g/evaluator/monte_carlo.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <nlohmann/json.hpp>

#include "nr5g/evaluator/report.hpp"
#include "nr5g/nav/chi2.hpp"

namespace fs = std::filesystem;

namespace nr5g::eval::mc {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

double percentile_nearest_rank(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) throw std::invalid_argument("percentile of an empty sample");
  if (!(p > 0.0 && p <= 100.0)) throw std::invalid_argument("percentile p must be in (0, 100]");
  const double n = static_cast<double>(sorted.size());
  // ceil(p/100 n) with a guard against p/100 n landing a rounding error above
  // a whole number (e.g. 0.9 * 10 = 9.000000000000002).
  const double r = p / 100.0 * n;
  std::size_t k = static_cast<std::size_t>(std::ceil(r - 1e-9 * std::max(1.0, r)));
  k = std::clamp<std::size_t>(k, 1, sorted.size());
  return sorted[k - 1];
}

ErrorCdf error_cdf(std::vector<double>& errors) {
  ErrorCdf c{errors.size(), kNaN, kNaN, kNaN, kNaN, kNaN, kNaN};
  if (errors.empty()) return c;
  std::sort(errors.begin(), errors.end());
  c.p50 = percentile_nearest_rank(errors, 50);
  c.p67 = percentile_nearest_rank(errors, 67);
  c.p80 = percentile_nearest_rank(errors, 80);
  c.p90 = percentile_nearest_rank(errors, 90);
  c.p95 = percentile_nearest_rank(errors, 95);
  c.max = errors.back();
  return c;
}

MeanStd mean_std(const std::vector<double>& v) {
  MeanStd m{v.size(), kNaN, kNaN};
  if (v.empty()) return m;
  double sum = 0.0;
  for (double x : v) sum += x;
  m.mean = sum / static_cast<double>(v.size());
  if (v.size() == 1) {
    m.std = 0.0;
    return m;
  }
  double ss = 0.0;
  for (double x : v) ss += (x - m.mean) * (x - m.mean);
  m.std = std::sqrt(ss / static_cast<double>(v.size() - 1));
  return m;
}

std::vector<ScoredSample> scored_samples(const std::vector<TumPose>& gt, const std::vector<TumPose>& est) {
  std::vector<ScoredSample> out;
  out.reserve(est.size());
  for (std::size_t i = 0; i < est.size(); ++i) {
    Eigen::Vector3d p;
    if (!interpolate(gt, est[i].stamp_ns, p)) continue;
    out.push_back({i, est[i].stamp_ns, (est[i].p - p).head<2>()});
  }
  return out;
}

double Availability::fraction() const {
  return grid ? static_cast<double>(available) / static_cast<double>(grid) : kNaN;
}

Availability availability(const std::vector<TumPose>& gt, const std::vector<TumPose>& est, time::Ns window_ns) {
  Availability a;
  a.grid = gt.size();
  std::size_t j = 0;  // the first estimate with stamp > t
  for (const auto& g : gt) {
    const time::Ns t = g.stamp_ns;
    while (j < est.size() && est[j].stamp_ns <= t) ++j;
    // est[j - 1] is the latest sample at or before t.
    if (j > 0 && est[j - 1].stamp_ns >= t - window_ns && est[j - 1].p.allFinite()) ++a.available;
  }
  return a;
}

std::vector<CovSample> read_cov_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::vector<CovSample> out;
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (n == 1) {
      if (line.rfind("stamp_ns,", 0) != 0) throw std::runtime_error(path + ":1: expected the header stamp_ns,...");
      continue;
    }
    if (line.empty()) continue;
    long long t = 0;
    double xx = 0, xy = 0, yy = 0;
    if (std::sscanf(line.c_str(), "%lld,%lf,%lf,%lf", &t, &xx, &xy, &yy) != 4)
      throw std::runtime_error(path + ":" + std::to_string(n) + ": expected stamp_ns,c_xx,c_xy,c_yy");
    CovSample c{static_cast<time::Ns>(t), Eigen::Matrix2d()};
    c.cov << xx, xy, xy, yy;
    out.push_back(c);
  }
  return out;
}

NeesSum nees_2d(const std::vector<TumPose>& gt, const std::vector<TumPose>& est, const std::vector<CovSample>& cov) {
  NeesSum s;
  constexpr time::Ns kTol = 1000;  // 1 us
  std::size_t j = 0;
  for (const auto& x : scored_samples(gt, est)) {
    while (j < cov.size() && cov[j].stamp_ns < x.stamp_ns - kTol) ++j;
    if (j >= cov.size() || cov[j].stamp_ns > x.stamp_ns + kTol) {
      ++s.unmatched;
      continue;
    }
    const Eigen::LLT<Eigen::Matrix2d> llt(cov[j].cov);
    if (llt.info() != Eigen::Success || !cov[j].cov.allFinite()) {
      ++s.singular;
      continue;
    }
    s.sum += x.e_xy.dot(llt.solve(x.e_xy));
    ++s.count;
  }
  return s;
}

// ---- aggregation --------------------------------------------------------------

namespace {

int rank_of(const std::string& stem) {
  const auto& k = estimate_kinds();
  for (std::size_t i = 0; i < k.size(); ++i)
    if (stem == k[i].file_stem) return static_cast<int>(i);
  return static_cast<int>(k.size());
}

struct Pool {
  std::string reference;
  std::size_t drops = 0, drops_with_cov = 0;
  std::vector<double> errors, rmse, avail, anees, pcrb, ratio;
  std::size_t drops_with_pcrb = 0;
  Availability a;
  NeesSum nees;
};

}  // namespace

McReport evaluate_drops(const McConfig& cfg, const std::vector<DropInput>& inputs) {
  McReport r;
  r.config = cfg;
  std::map<std::string, Pool> pools;
  for (const auto& in : inputs) {
    DropResult d;
    d.seed = in.seed;
    d.exit_code = in.exit_code;
    d.wall_s = in.wall_s;
    if (in.exit_code != 0)
      d.problems.push_back(in.exit_code < 0 ? "batch_runner never finished (no exit status recorded)"
                                            : "batch_runner exited " + std::to_string(in.exit_code));
    const fs::path sdir = fs::path(in.run_dir) / cfg.scenario;
    const fs::path pdir = sdir / cfg.profile;
    if (!fs::exists(sdir / "ground_truth.tum") || !fs::is_directory(pdir)) {
      d.problems.push_back("no results in " + pdir.string());
      r.drops.push_back(std::move(d));
      continue;
    }
    try {
      // The run's health as nr5g_report assesses it (thin or missing outputs,
      // divergence, unfinished files).
      const RunReport rep = evaluate_run(in.run_dir);
      if (cfg.write_drop_reports) {
        write_summary_json(rep, in.run_dir + "/summary.json");
        write_report_markdown(rep, in.run_dir + "/report.md");
      }
      const ScenarioResult* s = nullptr;
      for (const auto& x : rep.scenarios)
        if (x.name == cfg.scenario) s = &x;
      const ProfileResult* p = s ? rep.profile(*s, cfg.profile) : nullptr;
      for (const auto& u : rep.unfinished_scenarios) d.problems.push_back(u + ": ground_truth.tum never finished");
      if (!p) {
        d.problems.push_back("nr5g_report found no " + cfg.scenario + "/" + cfg.profile + " run");
        r.drops.push_back(std::move(d));
        continue;
      }
      for (const auto& c : p->health.causes)
        d.problems.push_back(std::string("FAILED [") + kind_name(c.kind) + "]: " + c.text);
      const auto gt = read_tum((sdir / "ground_truth.tum").string());
      const auto gt_antenna = s->have_antenna ? read_tum((sdir / "ground_truth_antenna.tum").string()) : gt;
      for (const auto& e : p->estimates) {
        const bool antenna = e.reference == "ground_truth_antenna.tum";
        const auto& ref = antenna ? gt_antenna : gt;
        const auto est = read_tum((pdir / (e.name + ".tum")).string());
        DropEstimate de;
        de.name = e.name;
        de.scored = e.whole.count;
        de.rmse_m = e.whole.rmse_m;
        // Availability over the grid of the estimate's own reference (the same stamps).
        de.avail = availability(ref, est, cfg.window_ns);
        Pool& pool = pools[e.name];
        pool.reference = e.reference;
        ++pool.drops;
        for (const auto& x : scored_samples(ref, est)) pool.errors.push_back(x.e_xy.norm());
        if (de.scored) pool.rmse.push_back(de.rmse_m);
        pool.avail.push_back(de.avail.fraction());
        pool.a.grid += de.avail.grid;
        pool.a.available += de.avail.available;
        if (e.have_pcrb && std::isfinite(e.pcrb_whole.base_rms_m) && e.pcrb_whole.base_rms_m > 0.0 && de.scored) {
          de.have_pcrb = true;
          de.pcrb_rms_m = e.pcrb_whole.base_rms_m;
          de.rmse_over_pcrb = de.rmse_m / de.pcrb_rms_m;
          ++pool.drops_with_pcrb;
          pool.pcrb.push_back(de.pcrb_rms_m);
          pool.ratio.push_back(de.rmse_over_pcrb);
        }
        const fs::path cov = pdir / (e.name + ".cov.csv");
        if (fs::exists(cov)) {
          de.have_cov = true;
          de.nees = nees_2d(ref, est, read_cov_csv(cov.string()));
          ++pool.drops_with_cov;
          pool.nees.count += de.nees.count;
          pool.nees.sum += de.nees.sum;
          pool.nees.singular += de.nees.singular;
          pool.nees.unmatched += de.nees.unmatched;
          if (de.nees.count) pool.anees.push_back(de.nees.sum / static_cast<double>(de.nees.count) / 2.0);
        }
        d.estimates.push_back(std::move(de));
      }
    } catch (const std::exception& ex) {
      d.problems.push_back(std::string("cannot score: ") + ex.what());
    }
    r.drops.push_back(std::move(d));
  }
  // An estimate some drops have and others not: the missing ones lost it.
  for (auto& d : r.drops) {
    if (d.estimates.empty()) continue;
    for (const auto& entry : pools) {
      const std::string& name = entry.first;  // not a structured binding: C++17 lambdas cannot capture one (clang)
      const bool has =
          std::any_of(d.estimates.begin(), d.estimates.end(), [&](const DropEstimate& e) { return e.name == name; });
      if (!has) d.problems.push_back("no " + name + ".tum (other drops have it)");
    }
  }
  for (const auto& d : r.drops)
    for (const auto& p : d.problems) r.problems.push_back("seed " + std::to_string(d.seed) + ": " + p);
  if (inputs.empty()) r.problems.push_back("no drops");

  std::vector<std::string> names;
  for (const auto& [name, pool] : pools) names.push_back(name);
  std::sort(names.begin(), names.end(), [](const std::string& a, const std::string& b) {
    const int ra = rank_of(a), rb = rank_of(b);
    return ra != rb ? ra < rb : a < b;
  });
  for (const auto& name : names) {
    Pool& pool = pools[name];
    EstimateMc e;
    e.name = name;
    e.reference = pool.reference;
    e.drops = pool.drops;
    e.cdf = error_cdf(pool.errors);
    e.sorted_errors = std::move(pool.errors);
    e.rmse = mean_std(pool.rmse);
    e.avail = pool.a;
    e.avail_per_drop = mean_std(pool.avail);
    e.have_nees = pool.drops_with_cov == pool.drops && pool.nees.count > 0;
    e.nees = pool.nees;
    e.anees = pool.nees.count ? pool.nees.sum / static_cast<double>(pool.nees.count) / 2.0 : kNaN;
    e.anees_per_drop = mean_std(pool.anees);
    e.have_pcrb = pool.drops_with_pcrb > 0 && pool.drops_with_pcrb == pool.drops;
    e.pcrb_rms = mean_std(pool.pcrb);
    e.rmse_over_pcrb = mean_std(pool.ratio);
    if (!pool.anees.empty()) {
      const auto band = nav::anees_band_95(2.0 * static_cast<double>(pool.anees.size()));
      e.anees_lo = band.lo;
      e.anees_hi = band.hi;
    }
    r.estimates.push_back(std::move(e));
  }
  return r;
}

// ---- outputs --------------------------------------------------------------------

namespace {

nlohmann::ordered_json num(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); }

/// v with `decimals` fixed decimals, "-" when not finite.
std::string fmt(int decimals, double v) {
  if (!std::isfinite(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

std::string seeds_text(const std::vector<uint64_t>& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) out += (i ? ", " : "") + std::to_string(s[i]);
  return out;
}

std::string label_of(const std::string& stem) {
  for (const auto& k : estimate_kinds())
    if (stem == k.file_stem) return k.label;
  return stem == "localization_smoothed" ? "NR5G-SAM smoothed (offline)" : stem;
}

std::string verdict(double p90, double target) {
  if (!std::isfinite(p90)) return "-";
  return p90 <= target ? "meets" : "misses (x" + fmt(1, p90 / target) + ")";
}

bool tuning(const McReport& r) { return r.config.seed_set != "evaluation"; }

}  // namespace

std::string mc_summary_json(const McReport& r) {
  nlohmann::ordered_json j;
  j["schema"] = "nr5g-sam/monte-carlo/1";
  j["generated_by"] = "nr5g_mc_report";
  j["scenario"] = r.config.scenario;
  j["profile"] = r.config.profile;
  j["seed_set"] = r.config.seed_set;
  if (tuning(r))
    j["warning"] = "TUNING seeds: settings may be chosen on these drops, so these figures are not an evaluation";
  j["seeds"] = r.config.seeds;
  j["idealisations"] = r.config.idealisations;
  j["ok"] = r.ok();
  j["problems"] = r.problems;
  j["definitions"] = {
      {"drop", "one batch_runner run of the scenario and profile, every random stream seeded from the drop seed"},
      {"error", "|e_xy|, horizontal distance of an estimate sample to the ground truth interpolated at its stamp"},
      {"cdf", "nearest-rank percentiles x_(ceil(p/100 n)) of |e_xy| pooled over every scored sample of every drop"},
      {"rmse", "per drop sqrt(mean |e_xy|^2) (Eq. 17), then mean and sample std (n-1) across drops"},
      {"availability",
       "fraction of ground-truth stamps t at which the estimate has a sample with stamp in [t - window, t]; "
       "pooled = sum over drops / sum of grid points"},
      {"availability_window_s", time::to_sec(r.config.window_ns)},
      {"nees", "e_xy^T P_xy^-1 e_xy per sample (2 dof) where NAME.cov.csv exists; anees = mean NEES / 2 pooled"},
      {"anees_band_95",
       "chi^2 band of the mean of per-drop ANEES if each were chi^2(2)/2: indicative only (the samples of a drop "
       "are correlated in time)"},
      {"pcrb",
       "per drop the radio-inertial PCRB (pcrb.csv, the drop's own world: its NLoS labels and SNRs) RMS over the "
       "estimate's scored stamps, and RMSE / PCRB; mean and sample std across drops; base-point estimates only"},
      {"rel17_targets_h90_m", {{"commercial", kRel17CommercialH90_m}, {"iiot", kRel17IiotH90_m}}}};
  auto& ests = j["estimates"];
  ests = nlohmann::ordered_json::object();
  for (const auto& e : r.estimates) {
    nlohmann::ordered_json o;
    o["label"] = label_of(e.name);
    o["reference"] = e.reference;
    o["drops"] = e.drops;
    o["samples"] = e.cdf.n;
    o["cdf_m"] = {{"p50", num(e.cdf.p50)}, {"p67", num(e.cdf.p67)}, {"p80", num(e.cdf.p80)},
                  {"p90", num(e.cdf.p90)}, {"p95", num(e.cdf.p95)}, {"max", num(e.cdf.max)}};
    o["rmse_m"] = {{"mean", num(e.rmse.mean)}, {"std", num(e.rmse.std)}, {"drops", e.rmse.n}};
    o["availability"] = {{"pooled", num(e.avail.fraction())},
                         {"grid_points", e.avail.grid},
                         {"available_points", e.avail.available},
                         {"per_drop_mean", num(e.avail_per_drop.mean)},
                         {"per_drop_std", num(e.avail_per_drop.std)}};
    if (e.have_nees)
      o["nees"] = {{"samples", e.nees.count},
                   {"singular", e.nees.singular},
                   {"unmatched", e.nees.unmatched},
                   {"anees", num(e.anees)},
                   {"per_drop_mean", num(e.anees_per_drop.mean)},
                   {"per_drop_std", num(e.anees_per_drop.std)},
                   {"band_95", {num(e.anees_lo), num(e.anees_hi)}}};
    else
      o["nees"] = nullptr;
    if (e.have_pcrb)
      o["pcrb"] = {{"base_rms_m", {{"mean", num(e.pcrb_rms.mean)}, {"std", num(e.pcrb_rms.std)}}},
                   {"rmse_over_pcrb", {{"mean", num(e.rmse_over_pcrb.mean)}, {"std", num(e.rmse_over_pcrb.std)}}},
                   {"drops", e.pcrb_rms.n}};
    else
      o["pcrb"] = nullptr;
    o["rel17_h90"] = {{"commercial", verdict(e.cdf.p90, kRel17CommercialH90_m)},
                      {"iiot", verdict(e.cdf.p90, kRel17IiotH90_m)}};
    ests[e.name] = std::move(o);
  }
  auto& drops = j["drops"];
  drops = nlohmann::ordered_json::array();
  for (const auto& d : r.drops) {
    nlohmann::ordered_json o;
    o["seed"] = d.seed;
    o["dir"] = "seed-" + std::to_string(d.seed);
    o["exit_code"] = d.exit_code;
    o["wall_s"] = d.wall_s >= 0 ? num(d.wall_s) : nlohmann::ordered_json();
    o["ok"] = d.ok();
    o["problems"] = d.problems;
    auto& de = o["estimates"];
    de = nlohmann::ordered_json::object();
    for (const auto& e : d.estimates)
      de[e.name] = {{"samples", e.scored},
                    {"rmse_over_pcrb", e.have_pcrb ? num(e.rmse_over_pcrb) : nlohmann::ordered_json()},
                    {"rmse_m", e.scored ? num(e.rmse_m) : nlohmann::ordered_json()},
                    {"availability", num(e.avail.fraction())},
                    {"anees", e.have_cov && e.nees.count ? num(e.nees.sum / static_cast<double>(e.nees.count) / 2.0)
                                                         : nlohmann::ordered_json()}};
    drops.push_back(std::move(o));
  }
  return j.dump(2) + "\n";
}

std::string mc_report_markdown(const McReport& r) {
  std::ostringstream os;
  const auto& c = r.config;
  os << "# Monte Carlo evaluation: `" << c.scenario << "` / `" << c.profile << "`\n\n";
  if (tuning(r))
    os << "**TUNING SEEDS (" << c.seed_set
       << "): settings may be chosen on these drops; these figures are not an evaluation.**\n\n";
  if (!r.ok()) {
    os << "**FAILED: " << r.problems.size() << " problem(s); the figures below are NOT a clean result.**\n\n";
    for (const auto& p : r.problems) os << "- " << p << "\n";
    os << "\n";
  }
  const std::size_t clean = static_cast<std::size_t>(
      std::count_if(r.drops.begin(), r.drops.end(), [](const DropResult& d) { return d.ok(); }));
  os << "Seed set: **" << c.seed_set << "**, " << r.drops.size() << " drops (" << clean << " clean): seeds "
     << seeds_text(c.seeds) << ". Each drop is one `batch_runner` run with every random stream "
     << "seeded from its drop seed (docs/evaluation.md, \"Monte Carlo evaluation\").\n\n";
  os << "Idealisations of this scenario:";
  if (c.idealisations.empty())
    os << " (none stated in the scenario's `idealisations:`)\n";
  else {
    os << "\n\n";
    for (const auto& x : c.idealisations) os << "- " << x << "\n";
  }
  os << "\n## Horizontal error CDF, pooled over every drop\n\n"
     << "|e_xy| against the ground truth interpolated at each sample's stamp; nearest-rank percentiles over every "
        "scored sample of every drop; RMSE per drop (Eq. 17), mean ± sample std across drops; availability: "
        "fraction of ground-truth stamps with a sample at most "
     << fmt(2, time::to_sec(c.window_ns))
     << " s old; ANEES: mean horizontal NEES per dof (2 dof) where the covariance was recorded.\n\n";
  os << "| estimate | samples | p50 m | p67 m | p80 m | p90 m | p95 m | max m | RMSE m (mean ± std over drops) | "
        "availability | ANEES (95 % band) |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& e : r.estimates) {
    os << "| " << label_of(e.name) << " (`" << e.name << "`) | " << e.cdf.n << " | " << fmt(3, e.cdf.p50) << " | "
       << fmt(3, e.cdf.p67) << " | " << fmt(3, e.cdf.p80) << " | " << fmt(3, e.cdf.p90) << " | " << fmt(3, e.cdf.p95)
       << " | " << fmt(3, e.cdf.max) << " | " << fmt(3, e.rmse.mean) << " ± " << fmt(3, e.rmse.std) << " | "
       << fmt(4, e.avail.fraction()) << " | "
       << (e.have_nees ? fmt(2, e.anees) + " (" + fmt(2, e.anees_lo) + " – " + fmt(2, e.anees_hi) + ")"
                       : std::string("- (no covariance)"))
       << " |\n";
  }
  const bool any_pcrb =
      std::any_of(r.estimates.begin(), r.estimates.end(), [](const EstimateMc& e) { return e.have_pcrb; });
  if (any_pcrb) {
    os << "\n## Against the radio-inertial PCRB\n\n"
       << "Each drop's PCRB (`pcrb.csv`: the bound of its own world, docs/evaluation.md \"PCRB\") RMS over the "
          "estimate's scored stamps, and the drop's RMSE over it (1.0: at the bound); mean ± std across drops.\n\n"
       << "| estimate | PCRB RMS m | RMSE / PCRB |\n|---|---:|---:|\n";
    for (const auto& e : r.estimates)
      if (e.have_pcrb)
        os << "| " << label_of(e.name) << " (`" << e.name << "`) | " << fmt(3, e.pcrb_rms.mean) << " ± "
           << fmt(3, e.pcrb_rms.std) << " | " << fmt(2, e.rmse_over_pcrb.mean) << " ± " << fmt(2, e.rmse_over_pcrb.std)
           << " |\n";
  }
  os << "\n## 90th percentile beside the 3GPP Rel-17 targets\n\n"
     << "3GPP Rel-17 positioning study (TR 38.857) targets, horizontal error at the 90th percentile: about "
     << fmt(1, kRel17CommercialH90_m) << " m for commercial use cases, " << fmt(1, kRel17IiotH90_m)
     << " m for industrial IoT. The targets are over UEs; ours pool the samples of one trajectory's drops, so "
        "this is a like-for-like reading only as far as the scenario is representative.\n\n"
     << "| estimate | p90 m | commercial (" << fmt(1, kRel17CommercialH90_m) << " m) | IIoT ("
     << fmt(1, kRel17IiotH90_m) << " m) |\n|---|---:|---|---|\n";
  for (const auto& e : r.estimates)
    os << "| " << label_of(e.name) << " (`" << e.name << "`) | " << fmt(3, e.cdf.p90) << " | "
       << verdict(e.cdf.p90, kRel17CommercialH90_m) << " | " << verdict(e.cdf.p90, kRel17IiotH90_m) << " |\n";
  os << "\n## Drops\n\n| seed | exit | wall s | status |";
  for (const auto& e : r.estimates) os << " " << e.name << " RMSE m |";
  os << "\n|---:|---:|---:|---|";
  for (std::size_t i = 0; i < r.estimates.size(); ++i) os << "---:|";
  os << "\n";
  for (const auto& d : r.drops) {
    os << "| " << d.seed << " | " << d.exit_code << " | " << (d.wall_s >= 0 ? fmt(1, d.wall_s) : "-") << " | "
       << (d.ok() ? "ok" : "**FAILED**") << " |";
    for (const auto& e : r.estimates) {
      std::string cell = "-";
      for (const auto& x : d.estimates)
        if (x.name == e.name && x.scored) cell = fmt(3, x.rmse_m);
      os << " " << cell << " |";
    }
    os << "\n";
  }
  os << "\nCDF plot: `plots/cdf.png` (from `cdf.csv`). Per-drop files: `seed-<N>/`; each has its own `summary.json` "
        "and `report.md` from nr5g_report.\n";
  return os.str();
}

std::string mc_cdf_csv(const McReport& r) {
  std::ostringstream os;
  os << "estimate,quantile,error_m\n";
  for (const auto& e : r.estimates) {
    if (e.sorted_errors.empty()) continue;
    for (int k = 1; k <= 1000; ++k) {
      const double q = k / 1000.0;
      char b[96];
      std::snprintf(b, sizeof b, ",%.3f,%.6g\n", q, percentile_nearest_rank(e.sorted_errors, 100.0 * q));
      os << e.name << b;
    }
  }
  return os.str();
}

std::string mc_console(const McReport& r) {
  std::ostringstream os;
  const auto& c = r.config;
  if (!r.ok()) os << "FAILED (not a clean result, causes below): ";
  os << c.scenario << " / " << c.profile << ": " << r.drops.size() << " drops, " << c.seed_set << " seeds";
  if (tuning(r)) os << " (TUNING SEEDS: not an evaluation)";
  os << "\n";
  if (c.idealisations.empty()) os << "  idealisations: none stated (the scenario's `idealisations:` is empty)\n";
  for (const auto& x : c.idealisations) os << "  idealisation: " << x << "\n";
  os << "  estimate                  p50 m   p90 m   p95 m   max m   RMSE m (mean ± std)  avail   ANEES\n";
  for (const auto& e : r.estimates) {
    char b[256];
    std::snprintf(b, sizeof b, "  %-24s %7s %7s %7s %7s  %7s ± %-7s     %6s  %s\n", e.name.c_str(),
                  fmt(3, e.cdf.p50).c_str(), fmt(3, e.cdf.p90).c_str(), fmt(3, e.cdf.p95).c_str(),
                  fmt(3, e.cdf.max).c_str(), fmt(3, e.rmse.mean).c_str(), fmt(3, e.rmse.std).c_str(),
                  fmt(4, e.avail.fraction()).c_str(), e.have_nees ? fmt(2, e.anees).c_str() : "-");
    os << b;
  }
  if (r.ok()) {
    os << "all " << r.drops.size() << " drops clean\n";
  } else {
    os << "FAILED: " << r.problems.size() << " problem(s); these figures are not a clean result:\n";
    for (const auto& p : r.problems) os << "  FAILED " << p << "\n";
  }
  return os.str();
}

}  // namespace nr5g::eval::mc
