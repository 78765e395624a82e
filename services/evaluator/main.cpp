// evaluator: records ground truth and every estimate topic into the run's
// results folder as TUM files (docs/evaluation.md). Later it also computes
// the paper's tables; the recording is what everything else is checked from.
#include <map>
#include <memory>

#include "nr5g/common/shutdown.hpp"
#include "nr5g/dds/eigen_msg.hpp"
#include "nr5g/dds/service.hpp"
#include "nr5g/dds/status.hpp"
#include "nr5g/evaluator/results.hpp"
#include "nr5g/evaluator/tum.hpp"

namespace {

using nr5g::eval::TumPose;
using nr5g::eval::TumWriter;

using nr5g::dds::to_eigen;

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
    const nr5g::eval::ResultsLayout layout{out, scenario.name, scenario.profile};
    std::map<std::string, Track> tracks;
    auto track = [&](const std::string& name, const std::string& path) -> Track& {
      auto it = tracks.find(name);
      if (it == tracks.end()) it = tracks.emplace(name, Track{std::make_unique<TumWriter>(path)}).first;
      return it->second;
    };
    // Files are created on the first sample, so a run leaves only what it produced.
    auto pose_recorder = [&](const std::string& name) {
      return [&, name](const nr5g::msg::PoseEstimate& m, const nr5g::dds::ReceiveInfo&) {
        if (m.robot_id() != scenario.robot_id) return;
        track(name, layout.estimate_tum(name)).add({m.header().stamp_ns(), to_eigen(m.p_BinW()), to_eigen(m.q_BtoW())});
      };
    };

    nr5g::dds::Participant participant("evaluator", service.args().dds);
    nr5g::dds::StatusPublisher status(participant);
    auto gt = participant.reader<nr5g::msg::GroundTruth>(
        nr5g::dds::topic::kGroundTruth, [&](const nr5g::msg::GroundTruth& m, const nr5g::dds::ReceiveInfo&) {
          if (m.robot_id() != scenario.robot_id) return;
          status.set_scenario_time(m.header().stamp_ns());
          const Eigen::Quaterniond q = to_eigen(m.q_BtoW());
          track("ground_truth", layout.ground_truth_tum()).add({m.header().stamp_ns(), to_eigen(m.p_BinW()), q});
          // The UE antenna's true track: what a 5G fix (ue_fix) is scored against.
          track("ground_truth_antenna", layout.scenario_dir() + "/ground_truth_antenna.tum")
              .add({m.header().stamp_ns(), to_eigen(m.p_BinW()) + q * scenario.p_AinB, q});
        });
    auto fix = participant.reader<nr5g::msg::UeFix>(
        nr5g::dds::topic::kUeFix, [&](const nr5g::msg::UeFix& m, const nr5g::dds::ReceiveInfo&) {
          if (m.robot_id() != scenario.robot_id) return;
          track("ue_fix", layout.estimate_tum("ue_fix"))
              .add({m.header().stamp_ns(), to_eigen(m.p_AinW()), Eigen::Quaterniond::Identity()});
        });
    auto rssi = participant.reader<nr5g::msg::RssiPose>(
        nr5g::dds::topic::kRssiPose, [&](const nr5g::msg::RssiPose& m, const nr5g::dds::ReceiveInfo&) {
          if (m.robot_id() != scenario.robot_id) return;
          track("rssi_pose", layout.estimate_tum("rssi_pose"))
              .add({m.header().stamp_ns(), to_eigen(m.p_BinW()), Eigen::Quaterniond::Identity()});
        });
    auto ue_pose = participant.reader<nr5g::msg::PoseEstimate>(nr5g::dds::topic::kUePose, pose_recorder("ue_pose"));
    auto loc = participant.reader<nr5g::msg::PoseEstimate>(nr5g::dds::topic::kLocalization,
                                                            pose_recorder("localization"));
    status.set_state("running");
    spdlog::info("recording {} / {} into {}", scenario.name, scenario.profile, layout.scenario_dir());
    while (!nr5g::wait_for_shutdown(std::chrono::milliseconds(500))) {
    }
    // Stop the callbacks before closing files.
    gt.reset();
    fix.reset();
    rssi.reset();
    ue_pose.reset();
    loc.reset();
    std::lock_guard<std::mutex> lock(participant.callback_mutex());
    for (auto& [name, t] : tracks) {
      t.tum->close();
      const double span = nr5g::time::to_sec(t.last_ns - t.first_ns);
      spdlog::info("{}: {} poses over {:.2f} s ({:.1f} Hz){} -> {}", name, t.tum->count(), span,
                   span > 0 ? static_cast<double>(t.tum->count() - 1) / span : 0.0,
                   t.out_of_order ? fmt::format(", {} out-of-order dropped", t.out_of_order) : "",
                   t.tum->path());
    }
    if (tracks.empty()) spdlog::warn("nothing was recorded (no matching samples received)");
    return 0;
  });
}
