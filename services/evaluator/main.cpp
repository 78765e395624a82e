// evaluator: records ground truth and every estimate topic into the run's
// results folder as TUM files (docs/evaluation.md), the scenario's prior/post
// split as segments.json, and at shutdown what it saw of each stream
// (streams.json: rates, lost samples, reordering, pose latency, pose flags).
// nr5g_report scores the files and checks the run's health from them; the
// recording is what everything else is checked from. Only the stack's own
// producer of each topic is recorded (its DDS participant is named after
// the process: robot_sim for ground truth and IMU, ue_receiver for fixes,
// ...), never a row with a non-finite value; the others are counted
// (streams.json refused_not_stack / refused_non_finite, nr5g/status
// reasons not_stack_writer / non_finite) and logged. header.seq is
// accounted per writer.
#include <algorithm>
#include <cmath>
#include <deque>
#include <fstream>
#include <map>
#include <memory>
#include <set>

#include "nr5g/common/log.hpp"
#include "nr5g/common/shutdown.hpp"
#include "nr5g/dds/eigen_msg.hpp"
#include "nr5g/dds/input_guard.hpp"
#include "nr5g/dds/service.hpp"
#include "nr5g/dds/status.hpp"
#include "nr5g/evaluator/pcrb.hpp"
#include "nr5g/evaluator/results.hpp"
#include "nr5g/evaluator/segments.hpp"
#include "nr5g/evaluator/stream_stats.hpp"
#include "nr5g/evaluator/tum.hpp"
#include "nr5g/pipeline/run_config.hpp"

namespace {

using nr5g::eval::StreamStats;
using nr5g::eval::TumPose;
using nr5g::eval::TumWriter;

using nr5g::dds::to_eigen;

// streams.json names the PoseEstimate flag bits from the DDS-free core's table.
static_assert((1u << nr5g::eval::kPoseFlagBits[0].bit) == nr5g::msg::POSE_NO_RADIO, "kPoseFlagBits vs the IDL");
static_assert((1u << nr5g::eval::kPoseFlagBits[1].bit) == nr5g::msg::POSE_INITIALISING, "kPoseFlagBits vs the IDL");

/// One recorded stream: its TUM file and the span it covers.
struct Track {
  std::unique_ptr<TumWriter> tum;
  nr5g::time::Ns first_ns = -1;
  nr5g::time::Ns last_ns = -1;
  uint64_t out_of_order = 0;

  void add(const TumPose& pose) {
    if (last_ns >= 0 && pose.stamp_ns <= last_ns) {
      ++out_of_order;  // kept out of the file: TUM consumers expect increasing stamps
      return;
    }
    if (first_ns < 0) first_ns = pose.stamp_ns;
    last_ns = pose.stamp_ns;
    tum->write(pose);
  }
};

}  // namespace

int main(int argc, char** argv) {
  nr5g::dds::Service service("evaluator", "nr5g-sam evaluator: records ground truth and estimates");
  std::string out = "results/manual";
  service.cli().add_option("--out,-o", out, "run directory (results/<run>)")->capture_default_str();

  return service.run(argc, argv, [&](const nr5g::Scenario& scenario) {
    const auto run = nr5g::pipeline::parse_run_config(scenario);  // every section, checked once
    const nr5g::eval::ResultsLayout layout{out, scenario.name, scenario.profile};
    // The prior/post split travels with the run, so nr5g_report needs no config.
    try {
      nr5g::eval::write_segments(out, scenario, run.sim);
    } catch (const std::exception& e) {
      spdlog::warn("segments.json not written ({}): nr5g_report falls back to the scenario config", e.what());
    }
    std::map<std::string, Track> tracks;
    auto track = [&](const std::string& name, const std::string& path) -> Track& {
      auto it = tracks.find(name);
      if (it == tracks.end()) it = tracks.emplace(name, Track{std::make_unique<TumWriter>(path)}).first;
      return it->second;
    };
    // Stream statistics, one entry per topic created here before any reader,
    // so callbacks only update counters (and push one float for latency).
    namespace topic = nr5g::dds::topic;
    std::map<std::string, StreamStats> streams;
    streams.emplace(topic::kGroundTruth.name, StreamStats(false, "ground_truth.tum"));
    // IMU latency: the raw DDS hop robot_sim -> evaluator in this very run.
    streams.emplace(topic::kImu.name, StreamStats(true, ""));
    // End to end: an IMU sample's publication (robot_sim's source timestamp)
    // to the nr5g/localization sample it produced (same stamp) arriving here:
    // robot_sim -> factor_graph -> evaluator, two DDS hops and the smoother.
    const std::string kImuToLoc = "imu->localization";
    streams.emplace(kImuToLoc, StreamStats(true, ""));
    std::deque<std::pair<nr5g::time::Ns, nr5g::time::Ns>> imu_sent;  // (stamp, source wall), last 4 s at 200 Hz
    streams.emplace(topic::kUeFix.name, StreamStats(false, "ue_fix.tum"));
    streams.emplace(topic::kRssiPose.name, StreamStats(false, "rssi_pose.tum"));
    streams.emplace(topic::kUePose.name, StreamStats(true, "ue_pose.tum", true));
    streams.emplace(topic::kLocalization.name, StreamStats(true, "localization.tum", true));
    // The stack's producer of each recorded topic: the process whose
    // participant (by its DDS participant name) may write it.
    const std::map<std::string, std::string> producer{
        {topic::kGroundTruth.name, "robot_sim"}, {topic::kImu.name, "robot_sim"},
        {topic::kUeFix.name, "ue_receiver"},     {topic::kRssiPose.name, "rem_mapper"},
        {topic::kUePose.name, "pose_fusion"},    {topic::kLocalization.name, "factor_graph"}};
    nr5g::dds::Participant* dds = nullptr;                          // set below, before any reader
    std::map<nr5g::dds::ParticipantPrefix, std::string> strangers;  // logged once each
    nr5g::log::RateLimiter refused_log;
    nr5g::dds::InputGuard guard;  // bounded stamps per recorded topic (docs/topics.md, "Stamp rules")
    std::map<std::string, nr5g::time::StampGuard::StreamId> guard_streams;
    for (const auto& [name, process] : producer) guard_streams[name] = guard.stream(name);
    nr5g::time::Ns wall_first_ns = 0, wall_last_ns = 0;
    // A sample of the stack's producer of `name` is counted (seq per
    // writer); true when its values are also finite: to be recorded.
    auto count = [&](const std::string& name, const auto& header, const nr5g::dds::ReceiveInfo& ri,
                     bool finite) -> bool {
      StreamStats& s = streams.at(name);
      const auto who = dds->participant_name(ri.source);
      if (!who || *who != producer.at(name)) {
        s.refuse_not_stack();
        ri.reject("not_stack_writer");
        if (strangers.emplace(ri.source, who.value_or("?")).second)
          spdlog::warn("{}: not recording the writer of participant '{}': the stack's producer is {}", name,
                       who.value_or("(not discovered)"), producer.at(name));
        return false;
      }
      if (wall_first_ns == 0) wall_first_ns = ri.receive_wall_ns;
      wall_last_ns = ri.receive_wall_ns;
      uint64_t writer = 1469598103934665603ull;  // FNV-1a of the writer's participant
      for (uint8_t b : ri.source) writer = (writer ^ b) * 1099511628211ull;
      s.add_from(writer, header.seq(), header.stamp_ns(), ri.source_wall_ns, ri.receive_wall_ns);
      // Counted (it came, in its writer's sequence) but not recorded: a stamp
      // the guard refuses (one sample 1e6 s ahead would keep every later row
      // out of the TUM file), a non-finite value.
      if (!guard.admit(guard_streams.at(name), header.stamp_ns(), ri.counters)) {
        s.refuse_stamp();
        return false;
      }
      if (!finite) {
        s.refuse_non_finite();
        ri.reject("non_finite");
        uint64_t suppressed = 0;
        if (refused_log.allow(suppressed))
          spdlog::warn("{}: not recording a sample stamped {} with a non-finite value ({} similar suppressed)", name,
                       header.stamp_ns(), suppressed);
        return false;
      }
      return true;
    };
    auto finite = [](const auto& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); };
    auto finite_q = [](const auto& q) {
      return std::isfinite(q.x()) && std::isfinite(q.y()) && std::isfinite(q.z()) && std::isfinite(q.w());
    };
    // Files are created on the first sample, so a run leaves only what it produced.
    auto pose_recorder = [&](const std::string& name, const std::string& topic_name) {
      return [&, name, topic_name](const nr5g::msg::PoseEstimate& m, const nr5g::dds::ReceiveInfo& ri) -> bool {
        if (m.robot_id() != scenario.robot_id) return false;
        if (!count(topic_name, m.header(), ri, finite(m.p_BinW()) && finite_q(m.q_BtoW()))) return false;
        streams.at(topic_name).add_flags(m.flags());  // degraded-flag fractions for nr5g_report's health check
        track(name, layout.estimate_tum(name)).add({m.header().stamp_ns(), to_eigen(m.p_BinW()), to_eigen(m.q_BtoW())});
        return true;
      };
    };

    nr5g::dds::Participant participant("evaluator", service.args().dds);
    dds = &participant;
    nr5g::dds::StatusPublisher status(participant);
    auto gt = participant.batch_reader<nr5g::msg::GroundTruthBatch>(
        topic::kGroundTruth, [&](const nr5g::msg::GroundTruth& m, const nr5g::dds::ReceiveInfo& ri) {
          if (m.robot_id() != scenario.robot_id) return;
          if (!count(topic::kGroundTruth.name, m.header(), ri, finite(m.p_BinW()) && finite_q(m.q_BtoW()))) return;
          status.set_scenario_time(m.header().stamp_ns());
          const Eigen::Quaterniond q = to_eigen(m.q_BtoW());
          track("ground_truth", layout.ground_truth_tum()).add({m.header().stamp_ns(), to_eigen(m.p_BinW()), q});
          // The UE antenna's true track: what a 5G fix (ue_fix) is scored against.
          track("ground_truth_antenna", layout.scenario_dir() + "/ground_truth_antenna.tum")
              .add({m.header().stamp_ns(), to_eigen(m.p_BinW()) + q * scenario.p_AinB, q});
        });
    auto imu = participant.batch_reader<nr5g::msg::ImuBatch>(
        topic::kImu, [&](const nr5g::msg::Imu& m, const nr5g::dds::ReceiveInfo& ri) {
          if (m.robot_id() != scenario.robot_id) return;
          if (!count(topic::kImu.name, m.header(), ri, finite(m.f_B()) && finite(m.w_B()))) return;  // not recorded
          imu_sent.emplace_back(m.header().stamp_ns(), ri.source_wall_ns);
          if (imu_sent.size() > 800) imu_sent.pop_front();
        });
    auto& fix_stats = streams.at(topic::kUeFix.name);
    auto fix = participant.reader<nr5g::msg::UeFix>(
        topic::kUeFix, [&](const nr5g::msg::UeFix& m, const nr5g::dds::ReceiveInfo& ri) {
          if (m.robot_id() != scenario.robot_id) return;
          if (!count(topic::kUeFix.name, m.header(), ri, finite(m.p_AinW()))) return;
          if (!imu_sent.empty())
            fix_stats.add_behind_imu(nr5g::time::to_sec(imu_sent.back().first - m.header().stamp_ns()));
          track("ue_fix", layout.estimate_tum("ue_fix"))
              .add({m.header().stamp_ns(), to_eigen(m.p_AinW()), Eigen::Quaterniond::Identity()});
        });
    auto rssi = participant.reader<nr5g::msg::RssiPose>(
        topic::kRssiPose, [&](const nr5g::msg::RssiPose& m, const nr5g::dds::ReceiveInfo& ri) {
          if (m.robot_id() != scenario.robot_id) return;
          if (!count(topic::kRssiPose.name, m.header(), ri, finite(m.p_BinW()))) return;
          track("rssi_pose", layout.estimate_tum("rssi_pose"))
              .add({m.header().stamp_ns(), to_eigen(m.p_BinW()), Eigen::Quaterniond::Identity()});
        });
    auto ue_pose = participant.batch_reader<nr5g::msg::PoseEstimateBatch>(
        topic::kUePose, [rec = pose_recorder("ue_pose", topic::kUePose.name)](
                            const nr5g::msg::PoseEstimate& m, const nr5g::dds::ReceiveInfo& ri) { rec(m, ri); });
    auto& e2e_stats = streams.at(kImuToLoc);
    auto loc_recorder = pose_recorder("localization", topic::kLocalization.name);
    auto loc = participant.batch_reader<nr5g::msg::PoseEstimateBatch>(
        topic::kLocalization, [&](const nr5g::msg::PoseEstimate& m, const nr5g::dds::ReceiveInfo& ri) {
          if (!loc_recorder(m, ri)) return;  // another robot's, not the stack's, or not finite
          const auto it =
              std::lower_bound(imu_sent.begin(), imu_sent.end(), std::make_pair(m.header().stamp_ns(), INT64_MIN));
          if (it != imu_sent.end() && it->first == m.header().stamp_ns())
            e2e_stats.add(m.header().seq(), m.header().stamp_ns(), it->second, ri.receive_wall_ns);
        });
    // Samples DDS lost at the other processes' readers (their nr5g/status;
    // the stop order, upstream first, lets their last report reach here).
    std::map<std::string, std::map<std::string, std::uint64_t>> dds_lost, dds_joined_late;
    std::map<std::string, std::set<uint32_t>> pids;
    auto status_r = participant.reader<nr5g::msg::ProcessStatus>(
        topic::kStatus, [&](const nr5g::msg::ProcessStatus& m, const nr5g::dds::ReceiveInfo&) {
          const std::string process = m.process().to_string();
          if (process == participant.process_name()) return;  // its own losses are the seq gaps above
          pids[process].insert(m.pid());
          for (const auto& t : m.topics()) {
            if (t.is_writer()) continue;
            // Cumulative per process instance; the max across a restart.
            if (t.lost() > 0) {
              auto& n = dds_lost[process][t.topic().to_string()];
              n = std::max<std::uint64_t>(n, t.lost());
            }
            if (t.joined_late() > 0) {
              auto& n = dds_joined_late[process][t.topic().to_string()];
              n = std::max<std::uint64_t>(n, t.joined_late());
            }
          }
        });
    status.set_state("running");
    spdlog::info("recording {} / {} into {}", scenario.name, scenario.profile, layout.scenario_dir());
    status.ready();  // every reader is up: a lockstep robot_sim may start
    while (!nr5g::wait_for_shutdown(std::chrono::milliseconds(500))) {
    }
    // Stop the callbacks before closing files.
    gt.reset();
    imu.reset();
    fix.reset();
    rssi.reset();
    ue_pose.reset();
    loc.reset();
    status_r.reset();
    std::lock_guard<std::mutex> lock(participant.callback_mutex());
    for (auto& [name, t] : tracks) {
      t.tum->close();
      const double span = nr5g::time::to_sec(t.last_ns - t.first_ns);
      spdlog::info("{}: {} poses over {:.2f} s ({:.1f} Hz){} -> {}", name, t.tum->count(), span,
                   span > 0 ? static_cast<double>(t.tum->count() - 1) / span : 0.0,
                   t.out_of_order ? fmt::format(", {} out-of-order dropped", t.out_of_order) : "", t.tum->path());
    }
    if (tracks.empty()) spdlog::warn("nothing was recorded (no matching samples received)");
    for (const auto& [name, s] : streams)
      if (s.seq_gaps() || s.seq_out_of_order())
        spdlog::warn("{}: {} samples lost (seq gaps), {} out of order", name, s.seq_gaps(), s.seq_out_of_order());
    for (const auto& c : participant.counters())  // this process's own late joins
      if (!c->is_writer() && c->joined_late.load() > 0)
        dds_joined_late[participant.process_name()][c->topic()] = c->joined_late.load();
    std::vector<std::string> restarted;
    for (const auto& [process, ids] : pids)
      if (ids.size() > 1) restarted.push_back(process);
    try {
      const std::string path = layout.profile_dir() + "/streams.json";
      nr5g::eval::write_streams_json(path, streams,
                                     {scenario.name, scenario.profile, nr5g::time::to_sec(wall_last_ns - wall_first_ns),
                                      dds_lost, dds_joined_late, restarted});
      for (const auto& [process, topics] : dds_joined_late)
        for (const auto& [t, n] : topics)
          spdlog::warn("{} joined {} late: missed {} message(s) (its nr5g/status)", process, t, n);
      for (const auto& [process, topics] : dds_lost)
        for (const auto& [t, n] : topics) spdlog::warn("{} lost {} samples of {} (its nr5g/status)", process, n, t);
      spdlog::info("stream statistics -> {}", path);
    } catch (const std::exception& e) {
      spdlog::error("streams.json: {}", e.what());
    }
    // The radio-inertial PCRB of this trajectory (docs/evaluation.md, "PCRB")
    // from gnb_emulator's bound.csv, complete by now: it stops first. A few
    // seconds of CPU at normal priority (at nice 19 beside busy processes it
    // took minutes); the stacks give the evaluator the time.
    if (std::ifstream(layout.scenario_dir() + "/bound.csv")) {
      try {
        spdlog::info("pcrb.csv: {} samples",
                     nr5g::eval::write_pcrb(out, scenario.name, nr5g::pipeline::pcrb_model(run)));
      } catch (const std::exception& e) {
        spdlog::error("pcrb.csv not written: {}", e.what());
      }
    } else {
      spdlog::info("no {}/bound.csv (gnb_emulator without --out, or on another host): no pcrb.csv",
                   layout.scenario_dir());
    }
    return 0;
  });
}
