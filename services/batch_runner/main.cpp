// batch_runner: the cores of every service chained in one process, without
// DDS, as fast as the CPU allows and bit-for-bit deterministic. It writes the
// same results layout as a DDS run (docs/evaluation.md), so the two can be
// compared: robot_sim -> gnb_emulator -> ue_receiver -> pose_fusion (EKF),
// factor_graph (smoother) and rem_mapper (REMs, RSSI pose back into the
// smoother), in the order the DDS services see the data.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <map>
#include <optional>
#include <variant>

#include <CLI/CLI.hpp>

#include "nr5g/common/drop_seeds.hpp"
#include "nr5g/common/log.hpp"
#include "nr5g/common/scenario.hpp"
#include "nr5g/evaluator/pcrb.hpp"
#include "nr5g/evaluator/results.hpp"
#include "nr5g/evaluator/segments.hpp"
#include "nr5g/evaluator/tum.hpp"
#include "nr5g/factor_graph/factor_graph_node.hpp"
#include "nr5g/gnb_emulator/bound_writer.hpp"
#include "nr5g/gnb_emulator/gnb_node.hpp"
#include "nr5g/pipeline/run_config.hpp"
#include "nr5g/pose_fusion/pose_fusion_node.hpp"
#include "nr5g/pru/pru_node.hpp"
#include "nr5g/rem_mapper/rem_node.hpp"
#include "nr5g/robot_sim/csv_log.hpp"
#include "nr5g/robot_sim/sim_source.hpp"
#include "nr5g/ue_receiver/receiver_node.hpp"

namespace {

/// Ends a source at `end_ns` (the scenario's duration_s cut).
class CutSource : public nr5g::sim::SensorSource {
 public:
  CutSource(std::unique_ptr<nr5g::sim::SensorSource> inner, nr5g::time::Ns end_ns)
      : inner_(std::move(inner)), end_ns_(end_ns) {}
  std::optional<nr5g::sim::SensorEvent> next() override {
    auto ev = inner_->next();
    if (ev && nr5g::sim::stamp_of(*ev) > end_ns_) ev.reset();
    return ev;
  }

 private:
  std::unique_ptr<nr5g::sim::SensorSource> inner_;
  nr5g::time::Ns end_ns_;
};

/// NAME.cov.csv beside NAME.tum (--covariance): the horizontal position
/// covariance of each sample, for the NEES (docs/evaluation.md, "Monte Carlo
/// evaluation"). Opened on its first sample; a plain run writes none.
struct LazyCov {
  LazyCov(std::string p, bool on) : path(std::move(p)), enabled(on) {}
  LazyCov(const LazyCov&) = delete;
  LazyCov& operator=(const LazyCov&) = delete;
  ~LazyCov() {
    if (f) std::fclose(f);  // an aborted run leaves NAME.cov.csv.part, never a complete-looking file
  }
  std::string path;
  bool enabled = false;
  std::FILE* f = nullptr;
  std::string tmp;
  void write(nr5g::time::Ns t, const Eigen::Matrix2d& c) {
    if (!enabled) return;
    if (!f) {
      std::filesystem::create_directories(std::filesystem::path(path).parent_path());
      tmp = path + ".part";
      f = std::fopen(tmp.c_str(), "w");
      if (!f) throw std::runtime_error("cannot write " + tmp);
      std::fputs("stamp_ns,c_xx_m2,c_xy_m2,c_yy_m2\n", f);
    }
    std::fprintf(f, "%lld,%.9g,%.9g,%.9g\n", static_cast<long long>(t), c(0, 0), c(0, 1), c(1, 1));
  }
  void close() {
    if (!f) return;
    const bool ok = std::fclose(f) == 0;
    f = nullptr;
    if (!ok) throw std::runtime_error("cannot write " + tmp);
    std::filesystem::rename(tmp, path);
  }
};

struct Counts {
  uint64_t truth = 0, imu = 0, odom = 0, epochs = 0, fixes = 0, poses = 0, localizations = 0, rssi_poses = 0;
  uint64_t pru_epochs = 0, pru_updates = 0, pru_applied = 0;
};

/// A CSV opened on its first row, written to NAME.part and renamed on close
/// (a run without a PRU leaves none).
struct LazyCsv {
  LazyCsv(std::string p, std::string h) : path(std::move(p)), header(std::move(h)) {}
  LazyCsv(const LazyCsv&) = delete;
  LazyCsv& operator=(const LazyCsv&) = delete;
  ~LazyCsv() {
    if (f) std::fclose(f);
  }
  std::string path, header;
  std::FILE* f = nullptr;
  std::FILE* get() {
    if (!f) {
      std::filesystem::create_directories(std::filesystem::path(path).parent_path());
      f = std::fopen((path + ".part").c_str(), "w");
      if (!f) throw std::runtime_error("cannot write " + path + ".part");
      std::fputs(header.c_str(), f);
    }
    return f;
  }
  void close() {
    if (!f) return;
    const bool ok = std::fclose(f) == 0;
    f = nullptr;
    if (!ok) throw std::runtime_error("cannot write " + path + ".part");
    std::filesystem::rename(path + ".part", path);
  }
};

/// A TUM file opened on its first pose, so a run leaves only what it produced.
struct LazyTum {
  std::string path;
  std::unique_ptr<nr5g::eval::TumWriter> tum;
  void write(nr5g::time::Ns t, const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
    if (!tum) tum = std::make_unique<nr5g::eval::TumWriter>(path);
    tum->write({t, p, q});
  }
  void close() {
    if (tum) tum->close();
  }
};

/// Both RSSI solvers on the same inputs (map, RSSI vector, FEB centre) at
/// every epoch, scored against the true antenna position.
struct SolverComparison {
  uint64_t n = 0;
  double disc_sum2 = 0, ga_sum2 = 0, centre_sum2 = 0, disc_s = 0, ga_s = 0;
  std::mt19937_64 rng{12345};
  void add(const nr5g::rem_mapper::RadioMap& map, const std::vector<nr5g::rem_mapper::RssiSample>& rss,
           const Eigen::Vector2d& centre, const Eigen::Vector2d& truth, const nr5g::rem_mapper::RemConfig& cfg) {
    const auto t0 = nr5g::time::steady_now_ns();
    const auto d = nr5g::rem_mapper::solve_disc(map, rss, centre, cfg);
    const auto t1 = nr5g::time::steady_now_ns();
    const auto g = nr5g::rem_mapper::solve_ga(map, rss, centre, cfg, rng);
    const auto t2 = nr5g::time::steady_now_ns();
    if (!d.ok || !g.ok) return;
    ++n;
    disc_sum2 += (d.p_AinW - truth).squaredNorm();
    ga_sum2 += (g.p_AinW - truth).squaredNorm();
    centre_sum2 += (centre - truth).squaredNorm();
    disc_s += nr5g::time::to_sec(t1 - t0);
    ga_s += nr5g::time::to_sec(t2 - t1);
  }
  void report(const std::string& what) const {
    if (n == 0) return;
    const double k = static_cast<double>(n);
    spdlog::info(
        "{}: RSSI solvers on the same {} inputs (antenna 2D RMSE): default (disc posterior) {:.3f} m in "
        "{:.0f} us, GA {:.3f} m in {:.0f} us; the FEB centre alone {:.4f} m",
        what, n, std::sqrt(disc_sum2 / k), 1e6 * disc_s / k, std::sqrt(ga_sum2 / k), 1e6 * ga_s / k,
        std::sqrt(centre_sum2 / k));
  }
};

Counts run_one(const nr5g::pipeline::RunConfig& run, const std::string& out, double duration_s,
               const std::string& export_csv, bool compare_rssi, bool covariance, bool pcrb, bool rem_export) {
  namespace nav = nr5g::nav;
  const nr5g::Scenario& scenario = run.scenario;
  const nr5g::eval::ResultsLayout layout{out, scenario.name, scenario.profile};
  nr5g::eval::write_segments(out, scenario, run.sim);  // the prior/post split, as the evaluator service writes it
  const double limit_s = duration_s > 0 ? duration_s : scenario.duration_s;
  const nr5g::time::Ns end_ns = limit_s > 0 ? nr5g::time::from_sec(limit_s) : INT64_MAX;
  CutSource source(nr5g::sim::make_sim_source(run.sim), end_ns);
  nr5g::eval::TumWriter gt(layout.ground_truth_tum());
  nr5g::eval::TumWriter gt_antenna(layout.scenario_dir() + "/ground_truth_antenna.tum");
  nr5g::gnb_emulator::BoundWriter bound(layout.scenario_dir() + "/bound.csv", run.cells);
  LazyTum fix_tum{layout.estimate_tum("ue_fix"), nullptr};
  LazyTum pose_tum{layout.estimate_tum("ue_pose"), nullptr};
  LazyTum loc_tum{layout.estimate_tum("localization"), nullptr};
  LazyTum rssi_tum{layout.estimate_tum("rssi_pose"), nullptr};
  auto cov_path = [&](const char* stem) { return layout.profile_dir() + "/" + stem + ".cov.csv"; };
  LazyCov fix_cov{cov_path("ue_fix"), covariance}, pose_cov{cov_path("ue_pose"), covariance};
  LazyCov loc_cov{cov_path("localization"), covariance}, rssi_cov{cov_path("rssi_pose"), covariance};
  Counts n;
  SolverComparison cmp;

  // The nodes of every service, wired as the DDS topics wire the processes
  // (docs/architecture.md), in the order the lockstep DDS run delivers.
  nr5g::factor_graph::FactorGraphNode::Sink fg_sink;
  nr5g::rem_mapper::RemNode::Sink rem_sink;
  nr5g::pose_fusion::PoseFusionNode::Sink pf_sink;
  nr5g::ue_receiver::ReceiverNode::Sink rx_sink;
  nr5g::gnb_emulator::GnbNode::Sink gnb_sink;
  nr5g::pru::PruNode::Sink pru_sink;
  std::optional<nr5g::pru::PruNode> pru;
  // The PRU's results against the truth (docs/radio.md, "The PRU"): its
  // corrections per epoch and the UE's ranges with and without them.
  LazyCsv pru_csv(layout.scenario_dir() + "/pru_corrections.csv",
                  "stamp_ns,gnb_id,correction_m,sigma_m,epochs_used,truth_sync_tx_m,truth_shared_m,pru_nlos\n");
  LazyCsv ue_csv(
      layout.profile_dir() + "/pru_ue_ranges.csv",
      "stamp_ns,gnb_id,d_pru_m,nlos,corrected,correction_m,sigma_m,error_m,truth_sync_tx_m,truth_shared_m\n");
  LazyCsv pru_ranges_csv(layout.scenario_dir() + "/pru_ranges.csv",
                         "stamp_ns,gnb_id,reason,z_m,innovation_m,nlos_score,truth_nlos,truth_excess_m\n");
  std::vector<nr5g::radio::PrsObservation> ue_truth;  // the epoch being received (its truth)
  std::vector<double> sync_tx_m;                      // its sync + Tx TEG per cell, m
  std::map<uint32_t, std::size_t> cell_index;
  for (std::size_t i = 0; i < run.cells.size(); ++i) cell_index[run.cells[i].gnb_id] = i;
  // Built once their sinks are wired (the RSSI cycle makes the graph circular).
  std::optional<nr5g::factor_graph::FactorGraphNode> fg;
  std::optional<nr5g::rem_mapper::RemNode> rem;
  std::optional<nr5g::pose_fusion::PoseFusionNode> pf;
  std::optional<nr5g::ue_receiver::ReceiverNode> rx;

  // The BEB answers an epoch once the FEB has taken its IMU up to the
  // epoch's stamp (rem_mapper holds it for factor_graph's progress), so its
  // RSSI pose reaches the smoother after the epoch's keyframe and before
  // the next one, and after every sample of the epoch's stamp (rem_mapper's
  // tracker has its IMU and odometry up to there): the order of the
  // lockstep DDS run.
  struct RssEpoch {
    nr5g::radio::MeasurementEpoch meas;
    Eigen::Vector2d p_AinW_true;
  };
  std::deque<RssEpoch> rss_held;
  nr5g::time::Ns feb_ns = INT64_MIN;                      // factor_graph's progress: its latest IMU stamp
  Eigen::Vector2d p_AinW_true = Eigen::Vector2d::Zero();  // of the epoch being received
  Eigen::Vector3d p_ant_true = Eigen::Vector3d::Zero();
  std::map<uint32_t, bool> pru_nlos;  // the PRU's links' truth at its last epoch
  std::map<uint32_t, double> pru_excess_m;
  auto answer_up_to = [&](nr5g::time::Ns t) {
    while (!rss_held.empty() && rss_held.front().meas.stamp_ns <= t) {
      const RssEpoch& h = rss_held.front();
      if (compare_rssi) {
        const auto l = fg->smoother().latest();
        std::vector<nr5g::rem_mapper::RssiSample> rss;
        for (const auto& g : h.meas.gnbs)
          if (g.flags & nr5g::radio::kMeasRssiValid) rss.push_back({g.gnb_id, g.rssi_dbm});
        if (l.valid)
          cmp.add(rem->mapper().map(), rss, (l.p_BinW + l.q_BtoW * scenario.p_AinB).head<2>(), h.p_AinW_true, run.rem);
      }
      rem->measurements(h.meas);
      rss_held.pop_front();
    }
  };
  // nr5g/rssi_pose -> factor_graph.
  rem_sink.rssi_pose = [&](const nr5g::rem_mapper::RssiFix& rf) {
    rssi_tum.write(rf.stamp_ns, rf.p_BinW, Eigen::Quaterniond::Identity());
    rssi_cov.write(rf.stamp_ns, rf.cov.topLeftCorner<2, 2>());
    ++n.rssi_poses;
    nav::PositionFix f;
    f.stamp_ns = rf.stamp_ns;
    f.p_inW = rf.p_BinW;
    f.cov = rf.cov;
    f.point = nav::FixPoint::Base;
    fg->rssi_pose(f);
  };
  // nr5g/localization -> rem_mapper, the results.
  fg_sink.localization = [&](const nav::PoseWithCov& l) {
    rem->localization(l.stamp_ns, l.p_BinW, l.q_BtoW);
    loc_tum.write(l.stamp_ns, l.p_BinW, l.q_BtoW);
    loc_cov.write(l.stamp_ns, l.cov_p_theta.topLeftCorner<2, 2>());
    ++n.localizations;
  };
  // nr5g/ue_pose -> factor_graph (loose coupling).
  pf_sink.pose = [&](const nav::PoseWithCov& p) {
    pose_tum.write(p.stamp_ns, p.p_BinW, p.q_BtoW);
    pose_cov.write(p.stamp_ns, p.cov_p_theta.topLeftCorner<2, 2>());
    ++n.poses;
    nav::PositionFix f;
    f.stamp_ns = p.stamp_ns;
    f.p_inW = p.p_BinW;
    f.cov = p.cov_p_theta.topLeftCorner<3, 3>();
    f.point = nav::FixPoint::Base;
    fg->ue_pose(f);
  };
  // nr5g/ue_measurements -> factor_graph (tight) and rem_mapper (held for
  // the FEB); nr5g/ue_fix -> pose_fusion.
  rx_sink.epoch = [&](const nr5g::ue_receiver::ReceiverEpoch& e) {
    if (pru) {  // the UE's ranges against the truth (announced gNB positions, as the receiver knows them)
      for (const auto& g : e.measurements.gnbs) {
        if (!(g.flags & nr5g::radio::kMeasRangeValid)) continue;
        const auto t = std::find_if(ue_truth.begin(), ue_truth.end(),
                                    [&](const nr5g::radio::PrsObservation& o) { return o.gnb_id == g.gnb_id; });
        const auto c = std::find_if(rx->cells().list().begin(), rx->cells().list().end(),
                                    [&](const nr5g::radio::CellConfig& k) { return k.gnb_id == g.gnb_id; });
        if (t == ue_truth.end() || c == rx->cells().list().end()) continue;
        const Eigen::Vector3d& p_ant = p_ant_true;
        const double d_pru = (p_ant - run.pru.surveyed_position_m).norm();
        const bool corrected = g.flags & nr5g::radio::kMeasPruCorrected;
        // What a correction should remove for this UE: sync + Tx TEG and the
        // announced gNB position's error along this line of sight.
        const std::size_t ci = cell_index.at(g.gnb_id);
        const double shared = sync_tx_m[ci] + (p_ant - run.cells[ci].p_GinW).norm() - (p_ant - c->p_GinW).norm();
        std::fprintf(ue_csv.get(), "%lld,%u,%.3f,%d,%d,%.6f,%.6f,%.6f,%.6f,%.6f\n", static_cast<long long>(e.stamp_ns),
                     g.gnb_id, d_pru, t->truth.nlos ? 1 : 0, corrected ? 1 : 0, corrected ? g.pru_correction_m : 0.0,
                     g.range_sigma_m, g.range_m - (p_ant - c->p_GinW).norm(), sync_tx_m[ci], shared);
      }
    }
    fg->measurements(e.measurements);
    rss_held.push_back({e.measurements, p_AinW_true});
    if (!e.has_fix()) return;
    fix_tum.write(e.stamp_ns, e.result.fix.p_UinW, Eigen::Quaterniond::Identity());
    fix_cov.write(e.stamp_ns, e.result.fix.cov_p_m2.topLeftCorner<2, 2>());
    ++n.fixes;
    nav::PositionFix f;
    f.stamp_ns = e.stamp_ns;
    f.p_inW = e.result.fix.p_UinW;
    f.cov = e.result.fix.cov_p_m2;
    f.point = nav::FixPoint::Antenna;
    pf->fix(f);
  };
  // nr5g/prs -> ue_receiver, each epoch closed once it is out (--follow).
  gnb_sink.epoch = [&](const nr5g::gnb_emulator::NetworkEpoch& e) {
    ++n.epochs;
    bound.write(e.bound);
    p_AinW_true = e.pose.p_AinW.head<2>();
    p_ant_true = e.pose.p_AinW;
    if (pru) {
      ue_truth = e.observations;
      sync_tx_m.clear();
      for (const double s : e.sync_tx_s) sync_tx_m.push_back(nr5g::radio::kSpeedOfLight_mps * s);
    }
    for (const auto& o : e.observations) rx->prs(o);
    rx->close_through(e.pose.epoch_index);
    // The PRU's epoch after the UE's: its corrections apply from the next
    // epoch on (in a DDS run they arrive after the pru process has measured).
    if (pru && !e.pru_observations.empty()) {
      pru_nlos.clear();
      pru_excess_m.clear();
      for (const auto& o : e.pru_observations) {
        pru_nlos[o.gnb_id] = o.truth.nlos;
        pru_excess_m[o.gnb_id] = (o.truth.toa_s - o.truth.sync_error_s - o.truth.teg_s - o.truth.ue_clock_s) *
                                     nr5g::radio::kSpeedOfLight_mps -
                                 o.truth.range_m;
      }
      pru->epoch(e.pru_observations);
    }
  };
  // nr5g/pru_corrections -> ue_receiver.
  pru_sink.epoch = [&](const nr5g::pru::PruEpochResult& r) {
    ++n.pru_epochs;
    if (r.updated) ++n.pru_updates;
    for (const auto& u : r.ranges)
      std::fprintf(pru_ranges_csv.get(), "%lld,%u,%s,%.6f,%.6f,%.4f,%d,%.4f\n", static_cast<long long>(r.stamp_ns),
                   u.gnb_id, nr5g::pru::to_string(u.reason), u.z_m, u.innovation_m, u.nlos_score,
                   pru_nlos.count(u.gnb_id) && pru_nlos[u.gnb_id] ? 1 : 0,
                   pru_excess_m.count(u.gnb_id) ? pru_excess_m[u.gnb_id] : 0.0);
    for (const auto& g : r.corrections.gnbs) {
      // What the correction should be for a UE at the surveyed point: sync +
      // Tx TEG and the announced gNB position's error along that line of sight.
      const std::size_t ci = cell_index.at(g.gnb_id);
      const auto a = std::find_if(rx->cells().list().begin(), rx->cells().list().end(),
                                  [&](const nr5g::radio::CellConfig& k) { return k.gnb_id == g.gnb_id; });
      const Eigen::Vector3d& ps = run.pru.surveyed_position_m;
      const double shared = sync_tx_m[ci] + (ps - run.cells[ci].p_GinW).norm() - (ps - a->p_GinW).norm();
      std::fprintf(pru_csv.get(), "%lld,%u,%.6f,%.6f,%u,%.6f,%.6f,%d\n", static_cast<long long>(r.stamp_ns), g.gnb_id,
                   g.correction_m, g.sigma_m, g.epochs_used, sync_tx_m[ci], shared,
                   pru_nlos.count(g.gnb_id) && pru_nlos[g.gnb_id] ? 1 : 0);
    }
    rx->pru_corrections(r.corrections);
  };

  // The network first: every other node knows the gNBs from what it
  // announces (nr5g/cell_info: surveyed positions), never from `cells:`.
  nr5g::gnb_emulator::GnbNode gnb(run.radio, run.cells, run.channel, scenario.p_AinB, gnb_sink, run.pru_site());
  if (run.pru.enabled) pru.emplace(run.radio, run.rx, run.pru, run.epoch_ns(), pru_sink);
  fg.emplace(run.smoother, run.epoch_ns(), run.tdoa(), fg_sink);
  rem.emplace(run.rem, run.radio, gnb.cells(), run.ekf, scenario.p_AinB, scenario.seed, 0, rem_sink);
  pf.emplace(run.ekf, pf_sink);
  rx.emplace(run.radio, run.rx, run.epoch_ns(), run.tdoa(), rx_sink);
  for (const auto& c : gnb.cells()) {  // nr5g/cell_info
    rx->cell(c, static_cast<uint32_t>(gnb.cells().size()));
    fg->cell(c.gnb_id, c.p_GinW);
    if (pru) pru->cell(c, static_cast<uint32_t>(gnb.cells().size()));
  }

  while (auto ev = source.next()) {
    answer_up_to(std::min(feb_ns, nr5g::sim::stamp_of(*ev) - 1));
    if (const auto* s = std::get_if<nr5g::sim::TruthSample>(&*ev)) {
      ++n.truth;
      gt.write({s->stamp_ns, s->p_BinW, s->q_BtoW});
      gt_antenna.write({s->stamp_ns, s->p_BinW + s->q_BtoW * scenario.p_AinB, s->q_BtoW});
      gnb.ground_truth({s->stamp_ns, s->p_BinW, s->q_BtoW});
    } else if (const auto* imu = std::get_if<nav::ImuSample>(&*ev)) {
      ++n.imu;
      pf->imu(*imu);
      fg->imu(*imu);
      if (rem->tracks()) rem->imu(*imu);
      feb_ns = imu->stamp_ns;
    } else if (const auto* odom = std::get_if<nav::OdomSample>(&*ev)) {
      ++n.odom;
      pf->odom(*odom);
      fg->odom(*odom);
      if (rem->tracks()) rem->odom(*odom);
    }
  }
  answer_up_to(INT64_MAX);  // end of input
  rx->flush();
  answer_up_to(INT64_MAX);
  rem->drain();
  gt.close();
  gt_antenna.close();
  bound.close();
  pru_csv.close();
  pru_ranges_csv.close();
  ue_csv.close();
  if (pru) {
    n.pru_applied = rx->pru_table().applied();
    std::string rej;
    const auto& counts = pru->corrector().rejects();
    for (std::size_t i = 1; i < counts.size(); ++i)
      if (counts[i])
        rej += fmt::format(" {}={}", nr5g::pru::to_string(static_cast<nr5g::pru::PruReject>(i)), counts[i]);
    std::string refused;
    const auto& rc = rx->pru_table().refusals();
    for (std::size_t i = 1; i < rc.size(); ++i)
      if (rc[i])
        refused +=
            fmt::format(" {}={}", nr5g::ue_receiver::to_string(static_cast<nr5g::ue_receiver::PruRefusal>(i)), rc[i]);
    spdlog::info("PRU {}: {} epochs, {} updates; unused ranges:{}; UE ranges corrected: {}, refused:{}", run.pru.id,
                 n.pru_epochs, n.pru_updates, rej.empty() ? " none" : rej, n.pru_applied,
                 refused.empty() ? " none" : refused);
  }
  if (!pcrb) {
    spdlog::info("pcrb.csv skipped (--skip-pcrb)");
  } else {
    try {  // the radio-inertial bound of this trajectory (docs/evaluation.md, "PCRB")
      const std::size_t k = nr5g::eval::write_pcrb(out, scenario.name, nr5g::pipeline::pcrb_model(run));
      spdlog::info("pcrb.csv: {} samples", k);
    } catch (const std::exception& e) {
      spdlog::error("pcrb.csv not written: {}", e.what());
    }
  }
  fix_tum.close();
  pose_tum.close();
  loc_tum.close();
  rssi_tum.close();
  for (LazyCov* c : {&fix_cov, &pose_cov, &loc_cov, &rssi_cov}) c->close();
  std::filesystem::create_directories(layout.profile_dir());
  std::string rem_error;
  if (!rem_export)
    spdlog::info("REM export skipped (--skip-rem-export)");
  else if (!nr5g::rem_mapper::write_rem_exports(rem->mapper().map(), layout.profile_dir() + "/rem", &rem_error))
    spdlog::error("cannot export the REMs: {}", rem_error);
  spdlog::info("rem_mapper: {} measured cells; {}", rem->mapper().map().measured_cells(),
               rem->mapper().counters().summary());
  cmp.report(scenario.name + " / " + scenario.profile);
  if (pf) spdlog::info("pose_fusion: {} poses withheld; {}", pf->withheld(), pf->ekf().counters().summary());
  spdlog::info("factor_graph: {}", fg->smoother().counters().summary());
  fg->smoother().write_tum(layout.estimate_tum("localization_smoothed"));
  if (!export_csv.empty()) {
    CutSource src(nr5g::sim::make_sim_source(run.sim), end_ns);
    nr5g::sim::write_csv(export_csv + "/" + scenario.name, src);
    spdlog::info("sensor streams exported to {}/{}", export_csv, scenario.name);
  }
  return n;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("nr5g-sam batch runner: the whole pipeline in one process, no DDS", "batch_runner");
  std::vector<std::string> scenarios{"paper_fr1"};
  std::vector<std::string> profiles{"default"};
  std::string out = "results/batch";
  std::string export_csv;
  bool compare_rssi = false;
  double duration_s = 0.0;
  std::optional<uint64_t> drop_seed;
  bool covariance = false;
  bool skip_pcrb = false, skip_rem_export = false;
  app.add_option("--scenario,-s", scenarios, "scenario names or paths (several allowed)")->capture_default_str();
  app.add_option("--profile,-p", profiles, "profiles: default, paper (several allowed)")->capture_default_str();
  app.add_option("--out,-o", out, "run directory")->capture_default_str();
  app.add_flag("--compare-rssi-solvers", compare_rssi,
               "also run both RSSI solvers (default disc posterior, paper GA) on the same inputs at every epoch and "
               "log their RMSE and time");
  app.add_option("--export-csv", export_csv, "also write the sensor streams as replayable CSV into DIR/<scenario>");
  app.add_option("--duration", duration_s, "stop after this much scenario time, s (default: the scenario's duration_s)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--drop-seed", drop_seed,
                 "one Monte Carlo drop: seed every random stream from this drop seed (nr5g/common/drop_seeds.hpp; "
                 "default: the scenario's own seeds, a plain run)");
  app.add_flag("--covariance", covariance,
               "also write each estimate's horizontal covariance as <profile>/NAME.cov.csv (for the NEES)");
  app.add_flag("--skip-pcrb", skip_pcrb, "do not write pcrb.csv (the radio-inertial bound; a few s per run)");
  app.add_flag("--skip-rem-export", skip_rem_export,
               "do not write the REM exports (./nr5g eval's drops do not score the maps)");
  CLI11_PARSE(app, argc, argv);
  nr5g::log::init("batch_runner");

  try {
    for (const auto& scenario_name : scenarios) {
      for (const auto& profile : profiles) {
        nr5g::pipeline::RunConfig run = nr5g::pipeline::load_run_config(scenario_name, profile);
        if (drop_seed) {
          const nr5g::DropSeeds d = nr5g::drop_seeds(*drop_seed);
          run.sim.seed = d.robot_sim;
          run.channel.seed = d.channel;
          run.rx.seed = d.ue_receiver;
          run.scenario.seed = d.rem_mapper;
          spdlog::info("{} / {}: drop seed {}: robot_sim seed {}, channel.seed {}, ue_receiver.seed {}, rem_mapper {}",
                       run.scenario.name, profile, *drop_seed, d.robot_sim, d.channel, d.ue_receiver, d.rem_mapper);
        }
        const nr5g::Scenario& scenario = run.scenario;
        const auto t0 = nr5g::time::steady_now_ns();
        const Counts n =
            run_one(run, out, duration_s, export_csv, compare_rssi, covariance, !skip_pcrb, !skip_rem_export);
        spdlog::info(
            "{} / {}: {} truth, {} IMU, {} odometry samples, {} PRS epochs, {} fixes, {} EKF poses, "
            "{} localizations, {} RSSI poses in {:.1f} s -> {}",
            scenario.name, profile, n.truth, n.imu, n.odom, n.epochs, n.fixes, n.poses, n.localizations, n.rssi_poses,
            nr5g::time::to_sec(nr5g::time::steady_now_ns() - t0), out + "/" + scenario.name);
      }
    }
  } catch (const nr5g::config::ConfigError& e) {
    spdlog::critical("configuration error: {}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::critical("fatal: {}", e.what());
    return 1;
  }
  return 0;
}
