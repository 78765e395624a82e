#include "nr5g/evaluator/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "nr5g/common/drop_seeds.hpp"
#include "nr5g/evaluator/paper_reference.hpp"
#include "write_file.hpp"

namespace fs = std::filesystem;

namespace nr5g::eval {

const std::vector<EstimateKind>& estimate_kinds() {
  static const std::vector<EstimateKind> kinds{
      {"ue_fix", "5G positioning"}, {"ue_pose", "EKF"}, {"localization", "NR5G-SAM"}, {"rssi_pose", "RSSI"}};
  return kinds;
}

const ProfileResult* RunReport::profile(const ScenarioResult& s, const std::string& name) const {
  for (const auto& p : s.profiles)
    if (p.name == name) return &p;
  return nullptr;
}

bool RunReport::healthy() const {
  if (!unfinished_scenarios.empty()) return false;
  for (const auto& s : scenarios)
    for (const auto& p : s.profiles)
      if (!p.health.ok()) return false;
  return true;
}

namespace {

constexpr time::Ns kMinNs = INT64_MIN, kMaxNs = INT64_MAX;

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

/// The split: segments.json in the run, else the scenario's config file.
Segments find_segments(const fs::path& sdir) {
  if (fs::exists(sdir / "segments.json")) return read_segments_json((sdir / "segments.json").string());
  const std::string name = sdir.filename().string();
  const std::string cfg = scenario_path(name);
  if (!fs::exists(cfg)) return {};
  try {
    const Scenario sc = load_scenario(cfg, "default");
    Segments s = segments_of(sc.name, sim::parse_robot_sim_config(sc.root));
    s.source = cfg + " (no segments.json in the run: the config as it is now)";
    return s;
  } catch (const std::exception&) {
    return {};
  }
}

/// The scenario's `idealisations:` (its config file as it is now; the run
/// does not copy it). Empty and unknown when the file is not found.
void find_idealisations(const fs::path& sdir, ScenarioResult& r) {
  const std::string cfg = scenario_path(sdir.filename().string());
  if (!fs::exists(cfg)) return;
  try {
    r.idealisations = idealisations(load_scenario(cfg, "default"));
    r.idealisations_known = true;
  } catch (const std::exception&) {
  }
}

int rank_of(const std::string& stem) {
  const auto& k = estimate_kinds();
  for (std::size_t i = 0; i < k.size(); ++i)
    if (stem == k[i].file_stem) return static_cast<int>(i);
  return static_cast<int>(k.size());
}

ScenarioResult evaluate_scenario(const fs::path& sdir) {
  ScenarioResult r;
  r.name = sdir.filename().string();
  const auto gt = read_tum((sdir / "ground_truth.tum").string());
  r.ground_truth = summarize(gt);
  if (!gt.empty()) {
    r.gt_first_ns = gt.front().stamp_ns;
    r.gt_last_ns = gt.back().stamp_ns;
  }
  r.have_antenna = fs::exists(sdir / "ground_truth_antenna.tum");
  const auto gt_antenna = r.have_antenna ? read_tum((sdir / "ground_truth_antenna.tum").string()) : gt;
  r.segments = find_segments(sdir);
  find_idealisations(sdir, r);
  const time::Ns split = r.segments.known ? r.segments.split_ns : kMaxNs;
  std::size_t prs_epochs = 0, observable_epochs = 0;  // for the health checks
  if (fs::exists(sdir / "bound.csv")) {
    const auto heb = read_heb((sdir / "bound.csv").string());
    prs_epochs = heb.size();
    for (const auto& h : heb) observable_epochs += std::isfinite(h.heb_m) ? 1 : 0;
    r.have_bound = true;
    r.bound_whole = heb_rms(heb);
    r.bound_prior = heb_rms(heb, kMinNs, split - 1);
    r.bound_post = heb_rms(heb, split, kMaxNs);
  }
  std::vector<PcrbSample> pcrb;
  if (fs::exists(sdir / "pcrb.csv")) {
    pcrb = read_pcrb_csv((sdir / "pcrb.csv").string());
    r.have_pcrb = true;
    r.pcrb_whole = pcrb_rms(pcrb);
    r.pcrb_prior = pcrb_rms(pcrb, kMinNs, split - 1);
    r.pcrb_post = pcrb_rms(pcrb, split, kMaxNs);
  }
  std::vector<fs::path> pdirs;
  for (const auto& d : fs::directory_iterator(sdir))
    if (d.is_directory()) pdirs.push_back(d.path());
  std::sort(pdirs.begin(), pdirs.end());
  for (const auto& pdir : pdirs) {
    ProfileResult p;
    p.name = pdir.filename().string();
    std::vector<fs::path> files;
    std::vector<std::string> unfinished;  // NAME of each NAME.tum.part
    for (const auto& f : fs::directory_iterator(pdir)) {
      if (!f.is_regular_file()) continue;
      if (f.path().extension() == ".tum") files.push_back(f.path());
      const std::string fn = f.path().filename().string();
      if (fn.size() > 9 && fn.compare(fn.size() - 9, 9, ".tum.part") == 0)
        unfinished.push_back(fn.substr(0, fn.size() - 9));
    }
    std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
      const int ra = rank_of(a.stem().string()), rb = rank_of(b.stem().string());
      return ra != rb ? ra < rb : a < b;
    });
    const bool have_streams = fs::exists(pdir / "streams.json");
    if (files.empty() && unfinished.empty() && !have_streams) continue;  // not a profile folder (e.g. plots/)
    RunFacts facts;
    facts.scenario = r.name;
    facts.profile = p.name;
    facts.ground_truth_samples = gt.size();
    facts.ground_truth_first_ns = r.gt_first_ns;
    facts.ground_truth_last_ns = r.gt_last_ns;
    facts.have_bound = r.have_bound;
    facts.prs_epochs = prs_epochs;
    facts.observable_epochs = observable_epochs;
    for (const auto& f : files) {
      EstimateResult e;
      e.name = f.stem().string();
      // 5G fixes locate the UE antenna: score them against its true track.
      const bool antenna = e.name == "ue_fix" && r.have_antenna;
      e.reference = antenna ? "ground_truth_antenna.tum" : "ground_truth.tum";
      const auto est = read_tum(f.string());
      const auto& ref = antenna ? gt_antenna : gt;
      e.track = summarize(est);
      facts.estimates.push_back(estimate_facts(e.name, ref, est, divergence_limit_m(r.name, e.name)));
      e.whole = error_2d(ref, est);
      if (r.segments.known) {
        e.prior = error_2d(ref, est, kMinNs, split - 1);
        e.post = error_2d(ref, est, split, kMaxNs);
      }
      if (r.have_pcrb && !antenna) {
        // The bound over the stamps this estimate is scored on (it starts after its initialisation).
        auto over = [&](const Error2d& x) {
          return x.count ? pcrb_rms(pcrb, x.t_first_ns, x.t_last_ns) : PcrbStats{0, std::nan(""), std::nan("")};
        };
        e.have_pcrb = true;
        e.pcrb_whole = over(e.whole);
        e.pcrb_prior = over(e.prior);
        e.pcrb_post = over(e.post);
      }
      p.estimates.push_back(std::move(e));
    }
    if (have_streams) p.streams_json = read_text(pdir / "streams.json");
    for (const auto& stem : unfinished) {
      auto it = std::find_if(facts.estimates.begin(), facts.estimates.end(),
                             [&](const EstimateFacts& x) { return x.stem == stem; });
      if (it == facts.estimates.end()) {
        EstimateFacts x;
        x.stem = stem;
        it = facts.estimates.insert(facts.estimates.end(), x);
      }
      it->unfinished = true;
    }
    facts.streams_json = p.streams_json;
    p.health = assess_run(facts);
    r.profiles.push_back(std::move(p));
  }
  return r;
}

// ---- formatting -------------------------------------------------------------

/// v with `decimals` fixed decimals.
std::string fmt(int decimals, double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

/// Metres: two decimals from 1 m up (as the paper prints), three from 1 cm,
/// below that three significant digits (0.00121), trailing zeros dropped.
std::string m(double v) {
  if (!std::isfinite(v)) return "-";
  const double a = std::fabs(v);
  if (a >= 1.0) return fmt(2, v);
  const int decimals = a >= 0.01 ? 3 : std::min(7, 2 - static_cast<int>(std::floor(std::log10(std::max(a, 1e-9)))));
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  std::string s = b;
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

std::string pm(double rmse, double sd) { return m(rmse) + " ± " + m(sd); }
/// The paper's cells exactly as printed (two decimals).
std::string pm_paper(const paper::Cell& c) { return fmt(2, c.rmse_m) + " ± " + fmt(2, c.std_m); }

const EstimateResult* find_estimate(const ProfileResult* p, const std::string& name) {
  if (!p) return nullptr;
  for (const auto& e : p->estimates)
    if (e.name == name) return &e;
  return nullptr;
}

std::string our_cell(const ProfileResult* p, const std::string& name, bool post, bool segments_known) {
  if (!p) return "(no run)";
  const auto* e = find_estimate(p, name);
  if (!e) return "(not recorded)";
  if (!segments_known) return "(no split)";
  const auto& s = post ? e->post : e->prior;
  if (s.count == 0) return "(no samples)";
  return pm(s.rmse_m, s.std_m);
}

std::string segment_span(const ScenarioResult& s) {
  if (!s.segments.known) return "no split known: prior/post not scored";
  const double split = time::to_sec(s.segments.split_ns);
  std::string out = "prior t < " + fmt(2, split) + " s, post t >= " + fmt(2, split) + " s";
  if (s.segments.split_ns > s.gt_last_ns)
    out += " (the run ends at " + fmt(2, time::to_sec(s.gt_last_ns)) + " s: no post segment)";
  return out;
}

/// The Table 1/2 layout: rows = methods, columns = prior | post, each with the
/// paper's number and ours for the `paper` and `default` profiles.
std::string paper_table(const RunReport& rep, const ScenarioResult& s) {
  const paper::Table* t = paper::table_for_scenario(s.name);
  const ProfileResult* pp = rep.profile(s, "paper");
  const ProfileResult* pd = rep.profile(s, "default");
  std::ostringstream os;
  os << "### " << s.name << ": "
     << (t ? std::string(t->id) + " layout (" + std::string(t->setup) + ")" : "Table 1/2 layout")
     << ", 2D RMSE ± std of the 2D error, m\n\n";
  os << segment_span(s) << "; split from " << (s.segments.known ? s.segments.source : "-") << ".\n\n";
  // Every figure beside the idealisations of the world that produced it.
  if (!s.idealisations_known)
    os << "World: the scenario file was not found; its idealisations are unknown.\n\n";
  else if (s.idealisations.empty())
    os << "World: the scenario states no idealisations.\n\n";
  else {
    os << "World idealisations (the scenario's `idealisations:`):\n";
    for (const auto& x : s.idealisations) os << "- " << x << "\n";
    os << "\n";
  }
  // A failed run's column reads FAILED [k]; footnote k below names its causes.
  int footnotes = 0;
  const int kp = pp && !pp->health.ok() ? ++footnotes : 0;
  const int kd = pd && !pd->health.ok() ? ++footnotes : 0;
  auto ours = [&](const ProfileResult* p, int k, const char* stem, bool post) {
    return k ? "FAILED [" + std::to_string(k) + "]" : our_cell(p, stem, post, s.segments.known);
  };
  const std::string paper_hdr = t ? "paper " + std::string(t->id) : "paper";
  os << "| method | prior: " << paper_hdr << " | prior: ours `paper` | prior: ours `default` | post: " << paper_hdr
     << " | post: ours `paper` | post: ours `default` |\n";
  os << "|---|---:|---:|---:|---:|---:|---:|\n";
  auto paper_cell = [&](std::string_view method, bool post) -> std::string {
    if (!t) return "-";
    for (const auto& row : t->rows)
      if (row.method == method) return pm_paper(post ? row.post : row.prior);
    return "-";
  };
  for (const auto& k : estimate_kinds()) {
    const std::string method = k.label;
    const std::string paper_name = method == "5G positioning" ? "5G Positioning" : method;
    os << "| " << method << " (`" << k.file_stem << "`) | " << paper_cell(paper_name, false) << " | "
       << ours(pp, kp, k.file_stem, false) << " | " << ours(pd, kd, k.file_stem, false) << " | "
       << paper_cell(paper_name, true) << " | " << ours(pp, kp, k.file_stem, true) << " | "
       << ours(pd, kd, k.file_stem, true) << " |\n";
  }
  const std::string na = "not implemented";
  os << "| LIO-SAM (paper's baseline) | " << paper_cell("LIO-SAM", false) << " | " << na << " | " << na << " | "
     << paper_cell("LIO-SAM", true) << " | " << na << " | " << na << " |\n";
  // One bound.csv per scenario (the last profile run writes it).
  auto bound = [&](const BoundStats& b) {
    return s.have_bound && s.segments.known ? m(b.heb_rms_m) : std::string("-");
  };
  os << "| HEB bound (RMS, `bound.csv`) | - | " << bound(s.bound_prior) << " | " << bound(s.bound_prior) << " | - | "
     << bound(s.bound_post) << " | " << bound(s.bound_post) << " |\n";
  // The bound of the fused output at the base (IMU, ranges, odometry; pcrb.csv)
  // over the stamps each profile's localization is scored on.
  auto pcrb = [&](const ProfileResult* p, bool post) {
    if (p == nullptr || !s.segments.known) return std::string("-");
    for (const auto& e : p->estimates)
      if (e.name == "localization" && e.have_pcrb) return m((post ? e.pcrb_post : e.pcrb_prior).base_rms_m);
    return std::string("-");
  };
  os << "| PCRB radio-inertial, base (RMS, `pcrb.csv`) | - | " << pcrb(pp, false) << " | " << pcrb(pd, false)
     << " | - | " << pcrb(pp, true) << " | " << pcrb(pd, true) << " |\n";
  if (footnotes) os << "\n";
  for (const auto& [k, p] : {std::pair{kp, pp}, std::pair{kd, pd}}) {
    if (!k) continue;
    os << "FAILED [" << k << "] `" << p->name << "` run:";
    for (std::size_t i = 0; i < p->health.causes.size(); ++i) os << (i ? "; " : " ") << p->health.causes[i].text;
    os << "\n";
  }
  return os.str();
}

std::string ratio(double rmse, const BoundStats& b) {
  return std::isfinite(b.heb_rms_m) && b.heb_rms_m > 0 ? fmt(2, rmse / b.heb_rms_m) : "-";
}

std::string detail_table(const ScenarioResult& s) {
  std::ostringstream os;
  os << "| profile | estimate | segment | samples | rate Hz | RMSE m | mean m | std m | std x / y m | bias x / y m | "
        "max m | Eq. 18 as printed m² | RMSE / HEB | RMSE / PCRB |\n";
  os << "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& p : s.profiles)
    for (const auto& e : p.estimates) {
      auto row = [&](const char* seg, const Error2d& x, const BoundStats& b, const PcrbStats& pc) {
        const std::string profile = p.health.ok() ? p.name : p.name + " (FAILED)";
        if (x.count == 0) {
          os << "| " << profile << " | " << e.name << " | " << seg
             << " | 0 | - | - | - | - | - | - | - | - | - | - |\n";
          return;
        }
        const bool pcrb_ok = e.have_pcrb && std::isfinite(pc.base_rms_m) && pc.base_rms_m > 0;
        os << "| " << profile << " | " << e.name << " | " << seg << " | " << x.count << " | " << fmt(1, x.rate_hz)
           << " | " << m(x.rmse_m) << " | " << m(x.mean_m) << " | " << m(x.std_m) << " | " << m(x.std_x_m) << " / "
           << m(x.std_y_m) << " | " << m(x.mean_x_m) << " / " << m(x.mean_y_m) << " | " << m(x.max_m) << " | "
           << m(x.eq18_as_printed_m2) << " | " << (x.count ? ratio(x.rmse_m, b) : "-") << " | "
           << (pcrb_ok ? fmt(2, x.rmse_m / pc.base_rms_m) : "-") << " |\n";
      };
      row("whole", e.whole, s.bound_whole, e.pcrb_whole);
      if (s.segments.known) {
        row("prior", e.prior, s.bound_prior, e.pcrb_prior);
        row("post", e.post, s.bound_post, e.pcrb_post);
      }
    }
  return os.str();
}

std::string streams_table(const ScenarioResult& s) {
  std::ostringstream os;
  bool any = false;
  for (const auto& p : s.profiles) {
    if (p.streams_json.empty()) continue;
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(p.streams_json);
    } catch (const std::exception& e) {
      os << "\n`" << p.name << "/streams.json` is malformed: " << e.what() << "\n";
      continue;
    }
    if (!any) {
      os << "| profile | topic | samples | rate Hz | seq gaps (lost) | seq out of order | stamp out of order | latency "
            "p50 / p99 / max ms |\n|---|---|---:|---:|---:|---:|---:|---:|\n";
      any = true;
    }
    if (!j.contains("topics")) continue;
    for (const auto& [topic, t] : j["topics"].items()) {
      std::string lat = "-";
      if (t.contains("latency_ms") && t["latency_ms"].value("samples", 0) > 0) {
        const auto& l = t["latency_ms"];
        lat = fmt(2, l.value("p50", 0.0)) + " / " + fmt(2, l.value("p99", 0.0)) + " / " + fmt(2, l.value("max", 0.0));
      }
      os << "| " << p.name << " | " << topic << " | " << t.value("samples", 0) << " | "
         << fmt(1, t.value("rate_hz", 0.0)) << " | " << t.value("seq_gaps", 0) << " | "
         << t.value("seq_out_of_order", 0) << " | " << t.value("stamp_out_of_order", 0) << " | " << lat << " |\n";
    }
  }
  return any ? os.str() : std::string("(no streams.json: a batch run, or the evaluator service did not finish)\n");
}

// ---- JSON -------------------------------------------------------------------

nlohmann::ordered_json num(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); }

nlohmann::ordered_json error_json(const Error2d& e, const BoundStats* b, bool have_bound,
                                  const PcrbStats* pc = nullptr) {
  nlohmann::ordered_json j;
  j["count"] = e.count;
  j["t_first_s"] = e.count ? num(time::to_sec(e.t_first_ns)) : nlohmann::ordered_json();
  j["t_last_s"] = e.count ? num(time::to_sec(e.t_last_ns)) : nlohmann::ordered_json();
  j["rate_hz"] = e.rate_hz;
  const bool c = e.count > 0;
  j["rmse_m"] = c ? num(e.rmse_m) : nlohmann::ordered_json();
  j["mean_m"] = c ? num(e.mean_m) : nlohmann::ordered_json();
  j["std_m"] = c ? num(e.std_m) : nlohmann::ordered_json();
  j["max_m"] = c ? num(e.max_m) : nlohmann::ordered_json();
  j["mean_x_m"] = c ? num(e.mean_x_m) : nlohmann::ordered_json();
  j["mean_y_m"] = c ? num(e.mean_y_m) : nlohmann::ordered_json();
  j["std_x_m"] = c ? num(e.std_x_m) : nlohmann::ordered_json();
  j["std_y_m"] = c ? num(e.std_y_m) : nlohmann::ordered_json();
  j["eq18_as_printed_m2"] = c ? num(e.eq18_as_printed_m2) : nlohmann::ordered_json();
  j["rmse_over_heb"] = c && have_bound && b && std::isfinite(b->heb_rms_m) && b->heb_rms_m > 0
                           ? num(e.rmse_m / b->heb_rms_m)
                           : nlohmann::ordered_json();
  if (pc != nullptr) {
    j["pcrb_base_rms_m"] = num(pc->base_rms_m);
    j["rmse_over_pcrb"] = c && std::isfinite(pc->base_rms_m) && pc->base_rms_m > 0 ? num(e.rmse_m / pc->base_rms_m)
                                                                                   : nlohmann::ordered_json();
  }
  return j;
}

nlohmann::ordered_json bound_json(const BoundStats& b) {
  return {{"epochs", b.epochs}, {"heb_rms_m", num(b.heb_rms_m)}};
}

nlohmann::ordered_json pcrb_json(const PcrbStats& b) {
  return {{"samples", b.samples}, {"base_rms_m", num(b.base_rms_m)}, {"antenna_rms_m", num(b.antenna_rms_m)}};
}

nlohmann::ordered_json health_json(const RunHealth& h) {
  nlohmann::ordered_json j;
  j["ok"] = h.ok();
  j["causes"] = nlohmann::ordered_json::array();
  for (const auto& c : h.causes)
    j["causes"].push_back({{"kind", kind_name(c.kind)}, {"check", c.check}, {"subject", c.subject}, {"text", c.text}});
  j["notes"] = h.notes;
  return j;
}

/// Every profile run, for the run-level health lines.
template <typename F>
void for_each_run(const RunReport& rep, F f) {
  for (const auto& s : rep.scenarios)
    for (const auto& p : s.profiles) f(s, p);
}

nlohmann::ordered_json paper_json() {
  nlohmann::ordered_json j;
  j["source"] =
      "Karfakis, Couceiro, Portugal, NR5G-SAM, Sensors 23 (2023), sec. 5, Tables 1 (FR1) and 2 (FR2): "
      "RMSE and standard deviation in m, prior/post LIO-SAM failure";
  for (const auto* t : {&paper::kTable1, &paper::kTable2}) {
    auto& o = j[std::string(t->setup)];
    o["table"] = std::string(t->id);
    for (const auto& r : t->rows)
      o["rows"][std::string(r.method)] = {{"prior", {{"rmse_m", r.prior.rmse_m}, {"std_m", r.prior.std_m}}},
                                          {"post", {{"rmse_m", r.post.rmse_m}, {"std_m", r.post.std_m}}}};
  }
  return j;
}

}  // namespace

RunReport evaluate_run(const std::string& run_dir) {
  const fs::path run(run_dir);
  if (!fs::is_directory(run)) throw std::runtime_error(run_dir + " is not a directory");
  RunReport rep;
  rep.run_dir = run_dir;
  std::vector<fs::path> sdirs;
  for (const auto& d : fs::directory_iterator(run)) {
    if (!d.is_directory()) continue;
    if (fs::exists(d.path() / "ground_truth.tum"))
      sdirs.push_back(d.path());
    else if (fs::exists(d.path() / "ground_truth.tum.part"))
      rep.unfinished_scenarios.push_back(d.path().filename().string());
  }
  std::sort(sdirs.begin(), sdirs.end());
  std::sort(rep.unfinished_scenarios.begin(), rep.unfinished_scenarios.end());
  for (const auto& s : sdirs) rep.scenarios.push_back(evaluate_scenario(s));
  return rep;
}

std::string summary_json(const RunReport& rep) {
  nlohmann::ordered_json j;
  j["schema"] = "nr5g-sam/summary/1";
  j["generated_by"] = "nr5g_report";
  j["run_dir"] = rep.run_dir;
  {
    // The run-level verdict (docs/evaluation.md, "Run health"); each profile has its own block too.
    nlohmann::ordered_json h;
    std::size_t runs = 0;
    nlohmann::ordered_json failed = nlohmann::ordered_json::array();
    for_each_run(rep, [&](const ScenarioResult& s, const ProfileResult& p) {
      ++runs;
      if (p.health.ok()) return;
      nlohmann::ordered_json c = nlohmann::ordered_json::array();
      for (const auto& x : p.health.causes) c.push_back(x.text);
      failed.push_back({{"run", s.name + "/" + p.name}, {"causes", c}});
    });
    h["ok"] = rep.healthy();
    h["exit_code"] = rep.exit_code();
    h["runs"] = runs;
    h["failed"] = failed;
    h["unfinished_scenarios"] = rep.unfinished_scenarios;
    j["health"] = h;
  }
  j["metrics"] = {
      {"error",
       "horizontal distance |e_xy| of each estimate sample to the ground truth linearly interpolated at "
       "its stamp; samples outside the ground truth's span are not scored"},
      {"rmse_m", "sqrt(mean |e_xy|^2), paper Eq. 17"},
      {"std_m", "population standard deviation of |e_xy| (our reading of Eq. 18; rmse^2 = mean^2 + std^2)"},
      {"std_x_m/std_y_m", "population standard deviation of each error component"},
      {"eq18_as_printed_m2", "sqrt(mean((e_x-mu_x)^2 (e_y-mu_y)^2)), Eq. 18 as printed: not a deviation, m^2"},
      {"rate_hz", "(count - 1) / (t_last - t_first) of the scored samples"},
      {"heb_rms_m", "sqrt(mean HEB^2) over the finite heb_m of bound.csv's epochs in the segment"},
      {"pcrb.base_rms_m/antenna_rms_m",
       "sqrt(mean of the 2D position PCRB variance) over pcrb.csv's 200 Hz samples "
       "in the segment: the radio-inertial bound (IMU, ranges, odometry)"},
      {"segments", "prior: stamp < split_ns; post: stamp >= split_ns"}};
  auto& scen = j["scenarios"];
  scen = nlohmann::ordered_json::object();
  for (const auto& s : rep.scenarios) {
    nlohmann::ordered_json o;
    o["ground_truth"] = {{"count", s.ground_truth.count},
                         {"t_first_s", time::to_sec(s.gt_first_ns)},
                         {"t_last_s", time::to_sec(s.gt_last_ns)},
                         {"rate_hz", s.ground_truth.rate_hz},
                         {"path_length_m", s.ground_truth.path_length_m},
                         {"antenna_track", s.have_antenna}};
    nlohmann::ordered_json seg;
    seg["known"] = s.segments.known;
    if (s.segments.known) {
      seg["split_ns"] = s.segments.split_ns;
      seg["split_s"] = time::to_sec(s.segments.split_ns);
      seg["barn_x_min_m"] = s.segments.barn_x_min_m;
      seg["source"] = s.segments.source;
      seg["prior"] = {{"from_s", time::to_sec(s.gt_first_ns)}, {"to_s", time::to_sec(s.segments.split_ns)}};
      seg["post"] = {{"from_s", time::to_sec(s.segments.split_ns)}, {"to_s", time::to_sec(s.gt_last_ns)}};
    }
    o["segments"] = seg;
    // The world's idealisations (null: the scenario file was not found).
    o["idealisations"] = s.idealisations_known ? nlohmann::ordered_json(s.idealisations) : nlohmann::ordered_json();
    // {whole, prior, post} of a per-segment statistic; null when absent.
    auto by_segment = [&](bool have, const auto& whole, const auto& prior, const auto& post, auto to_json) {
      if (!have) return nlohmann::ordered_json();
      return nlohmann::ordered_json{{"whole", to_json(whole)},
                                    {"prior", s.segments.known ? to_json(prior) : nlohmann::ordered_json()},
                                    {"post", s.segments.known ? to_json(post) : nlohmann::ordered_json()}};
    };
    o["bound"] = by_segment(s.have_bound, s.bound_whole, s.bound_prior, s.bound_post, bound_json);
    o["pcrb"] = by_segment(s.have_pcrb, s.pcrb_whole, s.pcrb_prior, s.pcrb_post, pcrb_json);
    auto& profs = o["profiles"];
    profs = nlohmann::ordered_json::object();
    for (const auto& p : s.profiles) {
      nlohmann::ordered_json po;
      auto& ests = po["estimates"];
      ests = nlohmann::ordered_json::object();
      for (const auto& e : p.estimates) {
        nlohmann::ordered_json eo;
        eo["file"] = p.name + "/" + e.name + ".tum";
        eo["reference"] = e.reference;
        eo["samples"] = e.track.count;
        const auto pc = [&](const PcrbStats& x) { return e.have_pcrb ? &x : nullptr; };
        eo["whole"] = error_json(e.whole, &s.bound_whole, s.have_bound, pc(e.pcrb_whole));
        eo["prior"] = s.segments.known ? error_json(e.prior, &s.bound_prior, s.have_bound, pc(e.pcrb_prior))
                                       : nlohmann::ordered_json();
        eo["post"] = s.segments.known ? error_json(e.post, &s.bound_post, s.have_bound, pc(e.pcrb_post))
                                      : nlohmann::ordered_json();
        ests[e.name] = std::move(eo);
      }
      po["health"] = health_json(p.health);
      if (p.streams_json.empty()) {
        po["streams"] = nullptr;
      } else {
        try {
          po["streams"] = nlohmann::ordered_json::parse(p.streams_json);
        } catch (const std::exception& ex) {
          po["streams"] = {{"error", std::string("streams.json malformed: ") + ex.what()}};
        }
      }
      profs[p.name] = std::move(po);
    }
    scen[s.name] = std::move(o);
  }
  j["paper_reference"] = paper_json();
  return j.dump(2) + "\n";
}

void write_summary_json(const RunReport& rep, const std::string& path) {
  detail::write_file_atomic(path, summary_json(rep));
}

std::string console_tables(const RunReport& rep) {
  std::ostringstream os;
  for (const auto& s : rep.scenarios) os << "\n" << paper_table(rep, s);
  return os.str();
}

std::string console_health(const RunReport& rep) {
  std::ostringstream os;
  std::size_t runs = 0, failed = 0, notes = 0;
  for_each_run(rep, [&](const ScenarioResult&, const ProfileResult& p) {
    ++runs;
    failed += p.health.ok() ? 0 : 1;
    notes += p.health.notes.size();
  });
  const std::string note_words =
      notes ? "; " + std::to_string(notes) + " note" + (notes > 1 ? "s" : "") + " in report.md" : std::string();
  if (rep.healthy()) {
    os << "run health: ok (" << runs << " run" << (runs == 1 ? "" : "s") << note_words << ")\n";
    return os.str();
  }
  os << "run health: FAILED: " << failed << " of " << runs << " runs";
  if (!rep.unfinished_scenarios.empty()) os << ", " << rep.unfinished_scenarios.size() << " scenario(s) unfinished";
  os << " (nr5g_report exits " << kExitRunFailed << "; causes in report.md and summary.json \"health\"" << note_words
     << ")\n";
  for (const auto& u : rep.unfinished_scenarios)
    os << "  FAILED " << u << " [incomplete]: ground_truth.tum was never finished (ground_truth.tum.part left): "
       << "the scenario was not scored\n";
  for_each_run(rep, [&](const ScenarioResult& s, const ProfileResult& p) {
    for (const auto& c : p.health.causes)
      os << "  FAILED " << s.name << "/" << p.name << " [" << kind_name(c.kind) << "]: " << c.text << "\n";
  });
  return os.str();
}

std::string report_markdown(const RunReport& rep) {
  std::ostringstream os;
  os << "# nr5g-sam run report: `" << rep.run_dir << "`\n\n"
     << "Recomputed by `nr5g_report` from the TUM files of this run; the same figures are in `summary.json`.\n\n"
     << "- **Error**: the horizontal distance |e_xy| of each estimate sample to the ground truth, linearly "
        "interpolated at the sample's stamp (2D, paper Eq. 17). `ue_fix` locates the UE antenna and is scored "
        "against `ground_truth_antenna.tum`; the other estimates against `ground_truth.tum` (the base).\n"
     << "- **RMSE ± std**: RMSE as Eq. 17; std is the population standard deviation of |e_xy|. Eq. 18 as printed "
        "in the paper, sqrt(1/n Σ (x_i−μ_x)²(y_i−μ_y)²), multiplies the two axes' squared deviations: the root of a "
        "fourth-order cross moment, in m², zero whenever one axis has no spread. It is not a deviation, so we use "
        "the std of the error norm (RMSE² = mean² + std²), and list the per-axis std and Eq. 18 as printed in the "
        "detail tables. For the std of the norm, std ≤ RMSE always; the paper's LIO-SAM cells (0.12 ± 0.26, "
        "52.87 ± 106.84) have std > RMSE, so its ± column is not this quantity and compares only loosely.\n"
     << "- **Segments**: the paper splits at LIO-SAM's failure, when the robot enters the open left half; ours "
        "at the same event, the first time the base's x < the barn's west edge. Prior: t < split, post: t ≥ split.\n"
     << "- **HEB**: RMS over the PRS epochs of the segment of the horizontal error bound in `bound.csv` "
        "(docs/evaluation.md). One `bound.csv` per scenario; the profile run last wrote it.\n"
     << "- **PCRB**: RMS over the segment of the radio-inertial posterior Cramér–Rao bound at the base in "
        "`pcrb.csv`: the best causal estimator's 2D error with the IMU, every gNB's range (σ = its CRLB) and the "
        "wheel-odometry velocity, evaluated along the true trajectory (docs/evaluation.md, \"PCRB\"). The "
        "bound for `localization` and `ue_pose`; the HEB is the one for `ue_fix`.\n"
     << "- **Paper columns**: the published Tables 1–2 (sec. 5), reference data in "
        "`services/evaluator/core/include/nr5g/evaluator/paper_reference.hpp`. The paper has no EKF, RSSI or "
        "bound rows, and our pipeline has no LIO-SAM.\n"
     << "- **Run health**: each scenario × profile run is checked for lost samples, missing or thin outputs, "
        "divergence and degraded pose flags (docs/evaluation.md, \"Run health\"); a failed run's cells read "
        "FAILED [k] and its causes follow the table.\n";
  if (!rep.healthy()) os << "\n**" << console_health(rep).substr(0, console_health(rep).find('\n')) << "**\n";
  for (const auto& u : rep.unfinished_scenarios)
    os << "\n**FAILED** `" << u << "`: ground_truth.tum was never finished (ground_truth.tum.part left); the "
       << "scenario was not scored.\n";
  for (const auto& s : rep.scenarios) {
    os << "\n## " << s.name << "\n\n" << paper_table(rep, s) << "\n";
    os << "#### Detail\n\nGround truth: " << s.ground_truth.count << " samples over "
       << fmt(2, s.ground_truth.duration_s) << " s (" << fmt(1, s.ground_truth.rate_hz) << " Hz), path "
       << fmt(1, s.ground_truth.path_length_m) << " m. HEB (RMS) whole run: "
       << (s.have_bound ? m(s.bound_whole.heb_rms_m) + " m over " + std::to_string(s.bound_whole.epochs) + " epochs"
                        : std::string("no bound.csv"))
       << ".\n\n"
       << detail_table(s) << "\n#### Streams (evaluator service)\n\n"
       << streams_table(s) << "\n#### Run health\n\n";
    for (const auto& p : s.profiles) {
      os << "- `" << p.name << "`: " << (p.health.ok() ? "ok" : "**FAILED**") << "\n";
      for (const auto& c : p.health.causes) os << "  - FAILED [" << kind_name(c.kind) << "]: " << c.text << "\n";
      for (const auto& n : p.health.notes) os << "  - note: " << n << "\n";
    }
  }
  if (rep.scenarios.empty()) os << "\n(no <scenario>/ground_truth.tum in this run)\n";
  return os.str();
}

void write_report_markdown(const RunReport& rep, const std::string& path) {
  detail::write_file_atomic(path, report_markdown(rep));
}

}  // namespace nr5g::eval
