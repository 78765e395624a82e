// Harness evaluator: the evaluator's recorders (services/evaluator/main.cpp)
// on hostile nr5g/ue_pose / nr5g/localization / nr5g/ue_fix / nr5g/rssi_pose
// samples: per writer sequence accounting (StreamStats), the InputGuard, the
// finite check, the TUM track (strictly increasing stamps) and at the end
// streams.json and the TUM files read back (read_tum, what nr5g_report
// reads). The upper bits of a record's tag pick its writer (tag / 10 % 4);
// a control record sets the sample infos' wall clocks (source, receive: 2 x
// 8 bytes; a writer sets its own source timestamp) or, when longer than 16
// bytes, is a TUM file's text given to read_tum. Invariants: no TUM row
// with a non-finite value or a stamp not after the previous one; every row
// read back; streams.json holds no nan/inf; read_tum throws
// std::runtime_error or returns finite stamps.
#include <unistd.h>
#include <filesystem>
#include <fstream>

#include "fuzz_run.hpp"
#include "nr5g/common/stamp_guard.hpp"
#include "nr5g/evaluator/stream_stats.hpp"
#include "nr5g/evaluator/tum.hpp"

namespace {

std::string tmp_dir() {
  static const std::string d = [] {
    const auto p = std::filesystem::temp_directory_path() / ("nr5g_fuzz_eval_" + std::to_string(getpid()));
    std::filesystem::create_directories(p);
    return p.string();
  }();
  return d;
}

bool finite3(const nr5g::msg::Vector3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

}  // namespace

NR5G_FUZZ_TARGET(evaluator) {
  using namespace nr5g;
  const std::string dir = tmp_dir();
  std::map<std::string, eval::StreamStats> streams;
  streams.emplace("nr5g/ue_fix", eval::StreamStats(false, "ue_fix.tum"));
  streams.emplace("nr5g/rssi_pose", eval::StreamStats(false, "rssi_pose.tum"));
  streams.emplace("nr5g/ue_pose", eval::StreamStats(true, "ue_pose.tum", true));
  streams.emplace("nr5g/localization", eval::StreamStats(true, "localization.tum", true));
  time::StampGuard guard;
  std::map<std::string, time::StampGuard::StreamId> ids;
  for (const auto& [name, s] : streams) ids[name] = guard.stream(name);
  struct Track {
    std::unique_ptr<eval::TumWriter> tum;
    time::Ns last = -1;
    std::size_t rows = 0;
  };
  std::map<std::string, Track> tracks;
  time::Ns source_wall = 0, receive_wall = 0;
  uint64_t writer = 0;
  auto record = [&](const std::string& topic, const msg::Header& h, bool finite, const eval::TumPose& pose,
                    uint32_t flags, bool has_flags) {
    eval::StreamStats& s = streams.at(topic);
    s.add_from(writer, h.seq(), h.stamp_ns(), source_wall, receive_wall);
    if (!time::accepted(guard.admit(ids.at(topic), h.stamp_ns()))) {
      s.refuse_stamp();
      return;
    }
    if (!finite) {
      s.refuse_non_finite();
      return;
    }
    if (has_flags) s.add_flags(flags);
    Track& t = tracks[topic];
    if (t.last >= 0 && pose.stamp_ns <= t.last) return;  // kept out: TUM stamps increase
    if (!t.tum) t.tum = std::make_unique<eval::TumWriter>(dir + "/" + std::to_string(tracks.size()) + ".tum");
    NR5G_FUZZ_REQUIRE(pose.p.allFinite() && pose.q.coeffs().allFinite() && pose.stamp_ns > t.last);
    t.tum->write(pose);
    t.last = pose.stamp_ns;
    ++t.rows;
  };
  auto pose_of = [](const msg::PoseEstimate& m) {
    return eval::TumPose{m.header().stamp_ns(), Eigen::Vector3d(m.p_BinW().x(), m.p_BinW().y(), m.p_BinW().z()),
                         Eigen::Quaterniond(m.q_BtoW().w(), m.q_BtoW().x(), m.q_BtoW().y(), m.q_BtoW().z())};
  };
  auto finite_q = [](const msg::Quaternion& q) {
    return std::isfinite(q.x()) && std::isfinite(q.y()) && std::isfinite(q.z()) && std::isfinite(q.w());
  };
  fuzz::Records records(data, size);
  uint8_t tag;
  const uint8_t* b;
  std::size_t n;
  thread_local msg::PoseEstimateBatch poses;
  thread_local msg::UeFix fix;
  thread_local msg::RssiPose rssi;
  while (records.next(tag, b, n)) {
    writer = (tag / fuzz::kTags) % 4;
    switch (tag % fuzz::kTags) {
      case fuzz::kPoses:
        if (!fuzz::decode(b, n, poses)) break;
        for (const auto& m : poses.samples())
          record(writer % 2 ? "nr5g/ue_pose" : "nr5g/localization", m.header(),
                 finite3(m.p_BinW()) && finite_q(m.q_BtoW()), pose_of(m), m.flags(), true);
        break;
      case fuzz::kUeFix:
        if (!fuzz::decode(b, n, fix)) break;
        record("nr5g/ue_fix", fix.header(), finite3(fix.p_AinW()),
               {fix.header().stamp_ns(), Eigen::Vector3d(fix.p_AinW().x(), fix.p_AinW().y(), fix.p_AinW().z()),
                Eigen::Quaterniond::Identity()},
               0, false);
        if (fuzz::finite(static_cast<double>(fix.header().stamp_ns())))
          streams.at("nr5g/ue_fix").add_behind_imu(static_cast<double>(fix.header().stamp_ns() % 1000000) * 1e-9);
        break;
      case fuzz::kRssiPose:
        if (!fuzz::decode(b, n, rssi)) break;
        record("nr5g/rssi_pose", rssi.header(), finite3(rssi.p_BinW()),
               {rssi.header().stamp_ns(), Eigen::Vector3d(rssi.p_BinW().x(), rssi.p_BinW().y(), rssi.p_BinW().z()),
                Eigen::Quaterniond::Identity()},
               0, false);
        break;
      case fuzz::kControl:
        if (n <= 16) {
          source_wall = fuzz::int64_of(b, std::min<std::size_t>(n, 8));
          receive_wall = n > 8 ? fuzz::int64_of(b + 8, n - 8) : receive_wall;
        } else {
          const std::string path = dir + "/input.tum";
          std::ofstream(path, std::ios::binary)
              .write(reinterpret_cast<const char*>(b), static_cast<std::streamsize>(n));
          try {
            for (const auto& p : eval::read_tum(path)) (void)p;
          } catch (const std::runtime_error&) {
          }
        }
        break;
      default:
        break;
    }
  }
  eval::StreamsContext ctx;
  ctx.scenario = "fuzz";
  ctx.profile = "default";
  const std::string json = eval::streams_json(streams, ctx);
  for (const char* bad : {"nan", "inf"}) NR5G_FUZZ_REQUIRE(json.find(bad) == std::string::npos);
  for (auto& [topic, t] : tracks) {
    if (!t.tum) continue;
    t.tum->close();
    const auto rows = eval::read_tum(t.tum->path());
    NR5G_FUZZ_REQUIRE(rows.size() == t.rows);
    for (std::size_t i = 1; i < rows.size(); ++i) NR5G_FUZZ_REQUIRE(rows[i].stamp_ns > rows[i - 1].stamp_ns);
    std::filesystem::remove(t.tum->path());
  }
  return 0;
}
