// nr5g_fuzz_seeds: records the bus traffic of the start of a real run as
// fuzz seeds (tests/fuzz/corpus/). The cores run as the batch runner chains
// them (robot_sim -> gnb_emulator -> ue_receiver -> pose_fusion,
// factor_graph, rem_mapper) and every sample a service would receive is
// written, in the order it would arrive, as one CDR record (fuzz_util.hpp).
//   nr5g_fuzz_seeds OUT_FILE [--scenario S] [--profile P] [--seconds T] [--prs-epochs N] [--rem MAP]
// --prs-epochs: how many epochs keep their PRS records (waveforms are ~5 kB
// per gNB: the corpus stays small).
#include <CLI/CLI.hpp>
#include <fstream>
#include <optional>

#include "fuzz_run.hpp"
#include "nr5g/factor_graph/factor_graph_node.hpp"
#include "nr5g/gnb_emulator/gnb_node.hpp"
#include "nr5g/nav_msg/convert.hpp"
#include "nr5g/pipeline/run_config.hpp"
#include "nr5g/pose_fusion/pose_fusion_node.hpp"
#include "nr5g/radio_msg/convert.hpp"
#include "nr5g/rem_mapper/rem_node.hpp"
#include "nr5g/robot_sim/sim_source.hpp"
#include "nr5g/ue_receiver/receiver_node.hpp"

namespace {

using namespace nr5g;

msg::Vector3 v3(const Eigen::Vector3d& v) {
  msg::Vector3 m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("nr5g_fuzz_seeds: a run's bus traffic as fuzz seed records", "nr5g_fuzz_seeds");
  std::string out, scenario = "smoke", profile = "default";
  double seconds = 1.5;
  int prs_epochs = 2;
  std::string rem_out;
  int poses_every = 1;
  bool pad = false;
  app.add_option("out", out, "output file")->required();
  app.add_option("--scenario", scenario)->capture_default_str();
  app.add_option("--profile", profile)->capture_default_str();
  app.add_option("--seconds", seconds, "scenario time recorded")->capture_default_str();
  app.add_option("--prs-epochs", prs_epochs, "epochs whose PRS observations are recorded")->capture_default_str();
  app.add_option("--poses-every", poses_every, "record every Nth ue_pose / localization sample")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_flag("--pad", pad, "append one byte (the harnesses that pick a profile by the length's parity)");
  app.add_option("--rem", rem_out, "also save rem_mapper's map at the end here (the rem_load seed)");
  CLI11_PARSE(app, argc, argv);

  const auto run = pipeline::load_run_config(scenario, profile);
  const uint32_t robot = run.scenario.robot_id;
  std::string bytes;
  uint32_t seq = 0;
  auto rec = [&](fuzz::Tag tag, const auto& m) { fuzz::append_record(bytes, tag, fuzz::encode(m)); };

  std::optional<factor_graph::FactorGraphNode> fg;
  std::optional<pose_fusion::PoseFusionNode> pf;
  std::optional<ue_receiver::ReceiverNode> rx;
  std::optional<rem_mapper::RemNode> rem;
  auto pose_batch = [&](const nav::PoseWithCov& p) {
    msg::PoseEstimateBatch b;
    b.robot_id(robot);
    msg::PoseEstimate e;
    nav_msg::to_msg(p, robot, e);
    e.header().seq(seq++);
    b.samples().push_back(e);
    b.header().stamp_ns(p.stamp_ns);
    return b;
  };
  factor_graph::FactorGraphNode::Sink fg_sink;
  uint64_t n_loc = 0, n_pose = 0;
  fg_sink.localization = [&](const nav::PoseWithCov& l) {
    if (n_loc++ % static_cast<uint64_t>(poses_every) == 0) rec(fuzz::kPoses, pose_batch(l));
    rem->localization(l.stamp_ns, l.p_BinW, l.q_BtoW);
  };
  pose_fusion::PoseFusionNode::Sink pf_sink;
  pf_sink.pose = [&](const nav::PoseWithCov& p) {
    if (n_pose++ % static_cast<uint64_t>(poses_every) == 0) rec(fuzz::kPoses, pose_batch(p));
  };
  rem_mapper::RemNode::Sink rem_sink;
  rem_sink.rssi_pose = [&](const rem_mapper::RssiFix& f) {
    msg::RssiPose m;
    m.robot_id(robot);
    m.header().stamp_ns(f.stamp_ns);
    m.p_BinW(v3(f.p_BinW));
    for (int i = 0; i < 9; ++i) m.cov()[static_cast<std::size_t>(i)] = f.cov(i / 3, i % 3);
    m.n_gnbs(f.n_gnbs);
    rec(fuzz::kRssiPose, m);
  };
  std::vector<radio::MeasurementEpoch> held;
  ue_receiver::ReceiverNode::Sink rx_sink;
  rx_sink.epoch = [&](const ue_receiver::ReceiverEpoch& e) {
    msg::UeMeasurements mm;
    radio_msg::to_msg(e.measurements, robot, mm);
    rec(fuzz::kMeasurements, mm);
    fg->measurements(e.measurements);
    held.push_back(e.measurements);  // to rem_mapper once localization has passed it
    if (!e.has_fix()) return;
    msg::UeFix f;
    f.robot_id(robot);
    f.header().stamp_ns(e.stamp_ns);
    f.epoch(static_cast<uint64_t>(e.epoch_index));
    f.p_AinW(v3(e.result.fix.p_UinW));
    for (int i = 0; i < 9; ++i) f.cov()[static_cast<std::size_t>(i)] = e.result.fix.cov_p_m2(i / 3, i % 3);
    f.quality(msg::FIX_OK);
    rec(fuzz::kUeFix, f);
    nav::PositionFix p = nav_msg::from_msg(f);
    pf->fix(p);
  };
  int epochs = 0;
  gnb_emulator::GnbNode::Sink gnb_sink;
  gnb_sink.epoch = [&](const gnb_emulator::NetworkEpoch& e) {
    for (const auto& o : e.observations) {
      if (epochs < prs_epochs) {
        msg::PrsObservation m;
        radio_msg::to_msg(o, robot, m);
        rec(fuzz::kPrs, m);
      }
      rx->prs(o);
    }
    ++epochs;
    rx->close_through(e.pose.epoch_index);
  };
  gnb_emulator::GnbNode gnb(run.radio, run.cells, run.channel, run.scenario.p_AinB, gnb_sink, run.pru_site());
  fg.emplace(run.smoother, run.epoch_ns(), run.tdoa(), fg_sink);
  pf.emplace(run.ekf, pf_sink);
  rx.emplace(run.radio, run.rx, run.epoch_ns(), run.tdoa(), rx_sink);
  rem.emplace(run.rem, run.radio, gnb.cells(), run.ekf, run.scenario.p_AinB, run.scenario.seed, 0, rem_sink);
  for (const auto& c : gnb.cells()) {
    const uint32_t n = static_cast<uint32_t>(gnb.cells().size());
    rec(fuzz::kCellInfo, radio_msg::to_msg(run.radio, c, n, 0));
    rx->cell(c, n);
    fg->cell(c.gnb_id, c.p_GinW);
  }
  auto source = sim::make_sim_source(run.sim);
  const time::Ns end = time::from_sec(seconds);
  while (auto ev = source->next()) {
    if (sim::stamp_of(*ev) > end) break;
    if (const auto* s = std::get_if<sim::TruthSample>(&*ev)) {
      gnb.ground_truth({s->stamp_ns, s->p_BinW, s->q_BtoW});
    } else if (const auto* imu = std::get_if<nav::ImuSample>(&*ev)) {
      msg::ImuBatch b;
      b.robot_id(robot);
      msg::Imu m;
      m.robot_id(robot);
      m.header().stamp_ns(imu->stamp_ns);
      m.header().seq(seq++);
      m.f_B(v3(imu->f_B));
      m.w_B(v3(imu->w_B));
      b.samples().push_back(m);
      b.header().stamp_ns(imu->stamp_ns);
      rec(fuzz::kImu, b);
      pf->imu(*imu);
      fg->imu(*imu);
    } else if (const auto* o = std::get_if<nav::OdomSample>(&*ev)) {
      msg::WheelOdomBatch b;
      b.robot_id(robot);
      msg::WheelOdom m;
      m.robot_id(robot);
      m.header().stamp_ns(o->stamp_ns);
      m.v_B(v3(o->v_B));
      m.w_B(v3(o->w_B));
      m.v_sigma_mps(o->v_sigma_mps);
      m.w_sigma_radps(o->w_sigma_radps);
      b.samples().push_back(m);
      rec(fuzz::kOdom, b);
      pf->odom(*o);
      fg->odom(*o);
    }
  }
  rx->flush();
  for (const auto& m : held) rem->measurements(m);
  rem->drain();
  if (!rem_out.empty()) {
    std::string error;
    if (!rem->mapper().map().save(rem_out, &error)) {
      std::fprintf(stderr, "cannot save %s: %s\n", rem_out.c_str(), error.c_str());
      return 1;
    }
    std::printf("%s: %zu measured cells (%s)\n", rem_out.c_str(), rem->mapper().map().measured_cells(),
                rem->mapper().counters().summary().c_str());
  }
  if (pad) bytes.push_back('\0');
  std::ofstream(out, std::ios::binary) << bytes;
  std::printf("%s: %zu bytes, %d PRS epochs (%d recorded)\n", out.c_str(), bytes.size(), epochs,
              std::min(epochs, prs_epochs));
  return 0;
}
