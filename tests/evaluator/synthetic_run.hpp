// A tiny results folder with known errors (docs/evaluation.md layout), for
// the report, summary and plot tests. 10 s of ground truth at 200 Hz along
// x = t, y = 0, z = 0; the prior/post split at 5 s.
#pragma once

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

#include "nr5g/evaluator/segments.hpp"
#include "nr5g/evaluator/tum.hpp"

namespace nr5g::eval::test {

namespace fs = std::filesystem;

inline constexpr time::Ns kSplitNs = 5'000'000'000;
inline constexpr time::Ns kEndNs = 10'000'000'000;

/// A fresh directory under the system temp dir, removed by the destructor.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag) {
    std::random_device rd;
    path = fs::temp_directory_path() / ("nr5g_eval_" + tag + "_" + std::to_string(rd()));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

inline Eigen::Vector3d truth_at(time::Ns t) { return {time::to_sec(t), 0.0, 0.0}; }

/// Writes a TUM file sampled every period_ns over [0, kEndNs], position
/// truth_at(t) + offset(t), only the stamps `keep` accepts (all without it).
inline void write_track(const fs::path& file, time::Ns period_ns,
                        const std::function<Eigen::Vector3d(time::Ns)>& offset,
                        const std::function<bool(time::Ns)>& keep = nullptr) {
  TumWriter w(file.string());
  for (time::Ns t = 0; t <= kEndNs; t += period_ns)
    if (!keep || keep(t)) w.write({t, truth_at(t) + offset(t), Eigen::Quaterniond::Identity()});
  w.close();
}

inline constexpr std::size_t kGtSamples = 2001;  // 200 Hz over [0, 10] s
inline constexpr std::size_t kFixEpochs = 251;   // 25 Hz over [0, 10] s; bound.csv has one NaN epoch

/// streams.json as the evaluator service writes it for a clean run of the
/// synthetic profile: every sample received, no seq gap, no pose flag.
inline nlohmann::ordered_json clean_streams_json() {
  auto topic = [](std::size_t n, double rate, const char* file) {
    nlohmann::ordered_json t{{"samples", n},          {"recorded_as", file ? nlohmann::ordered_json(file) : nullptr},
                             {"first_stamp_s", 0.0},  {"last_stamp_s", 10.0},
                             {"rate_hz", rate},       {"seq_gaps", 0},
                             {"seq_out_of_order", 0}, {"stamp_out_of_order", 0}};
    return t;
  };
  nlohmann::ordered_json j{{"schema", "nr5g-sam/streams/1"}, {"scenario", "paper_fr1"}, {"profile", "default"}};
  j["dds_lost"] = nlohmann::ordered_json::object();
  auto& t = j["topics"];
  t["nr5g/ground_truth"] = topic(kGtSamples, 200.0, "ground_truth.tum");
  t["nr5g/imu"] = topic(kGtSamples, 200.0, nullptr);
  t["nr5g/localization"] = topic(kGtSamples, 200.0, "localization.tum");
  t["nr5g/localization"]["latency_ms"] = {
      {"samples", kGtSamples}, {"p50", 1.25}, {"p99", 4.5}, {"max", 9.75}, {"mean", 1.5}};
  t["nr5g/localization"]["flags"] = {{"any", 0}, {"no_radio", 0}, {"initialising", 0}};
  t["nr5g/ue_fix"] = topic(kFixEpochs, 25.0, "ue_fix.tum");
  t["nr5g/ue_pose"] = topic(kGtSamples, 200.0, "ue_pose.tum");
  t["nr5g/ue_pose"]["flags"] = {{"any", 0}, {"no_radio", 0}, {"initialising", 0}};
  return j;
}

inline void write_json(const fs::path& file, const nlohmann::ordered_json& j) { std::ofstream(file) << j.dump(2); }

/// A complete, clean run: run/<scenario>/{ground_truth,ground_truth_antenna}.tum,
/// bound.csv (HEB 0.01 m prior, 0.02 m post, one NaN epoch), segments.json
/// (when with_split), and
///   default/ue_fix.tum        antenna + (0, 0.1): RMSE 0.1 against the antenna track
///   default/ue_pose.tum       (0, 0.2): 0.2 everywhere
///   default/localization.tum  (0.1, 0) prior, (0, 0.3) post
///   default/streams.json      clean_streams_json()
///   paper/ue_fix.tum          antenna + (0.2, 0): 0.2
///   paper/ue_pose.tum         (0.4, 0): 0.4
///   paper/localization.tum    (0.3, 0.4): 0.5 everywhere
///   (paper has no streams.json, as a batch run)
inline void make_synthetic_run(const fs::path& run, const std::string& scenario = "paper_fr1", bool with_split = true) {
  const fs::path s = run / scenario;
  const time::Ns gt_period = 5'000'000, fix_period = 40'000'000;
  write_track(s / "ground_truth.tum", gt_period, [](time::Ns) { return Eigen::Vector3d::Zero(); });
  write_track(s / "ground_truth_antenna.tum", gt_period, [](time::Ns) { return Eigen::Vector3d(0, 0, 1); });
  write_track(s / "default" / "ue_fix.tum", fix_period, [](time::Ns) { return Eigen::Vector3d(0, 0.1, 1); });
  write_track(s / "default" / "ue_pose.tum", gt_period, [](time::Ns) { return Eigen::Vector3d(0, 0.2, 0); });
  write_track(s / "default" / "localization.tum", gt_period,
              [](time::Ns t) { return t < kSplitNs ? Eigen::Vector3d(0.1, 0, 0) : Eigen::Vector3d(0, 0.3, 0); });
  write_track(s / "paper" / "ue_fix.tum", fix_period, [](time::Ns) { return Eigen::Vector3d(0.2, 0, 1); });
  write_track(s / "paper" / "ue_pose.tum", gt_period, [](time::Ns) { return Eigen::Vector3d(0.4, 0, 0); });
  write_track(s / "paper" / "localization.tum", gt_period, [](time::Ns) { return Eigen::Vector3d(0.3, 0.4, 0); });
  {
    std::ofstream b(s / "bound.csv");
    b << "stamp_s,epoch,n_gnbs,peb_m,heb_m,crlb_m_gnb1\n";
    int epoch = 0;
    for (time::Ns t = 0; t <= kEndNs; t += fix_period, ++epoch) {
      const bool nan_epoch = epoch == 3;
      b << time::to_sec(t) << "," << epoch << ",5,0.5," << (nan_epoch ? "nan" : (t < kSplitNs ? "0.01" : "0.02"))
        << ",0.001\n";
    }
  }
  if (with_split) {
    Segments seg;
    seg.known = true;
    seg.split_ns = kSplitNs;
    seg.barn_x_min_m = -6.0;
    seg.source = "synthetic";
    write_segments_json((s / "segments.json").string(), seg);
  }
  write_json(s / "default" / "streams.json", clean_streams_json());
}

}  // namespace nr5g::eval::test
