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
/// truth_at(t) + offset(t).
inline void write_track(const fs::path& file, time::Ns period_ns,
                        const std::function<Eigen::Vector3d(time::Ns)>& offset) {
  TumWriter w(file.string());
  for (time::Ns t = 0; t <= kEndNs; t += period_ns)
    w.write({t, truth_at(t) + offset(t), Eigen::Quaterniond::Identity()});
  w.close();
}

/// run/<scenario>/{ground_truth,ground_truth_antenna}.tum, bound.csv
/// (HEB 0.01 m prior, 0.02 m post, one NaN epoch), segments.json (when
/// with_split), and
///   default/ue_fix.tum        antenna + (0, 0.1): RMSE 0.1 against the antenna track
///   default/localization.tum  (0.1, 0) prior, (0, 0.3) post
///   paper/localization.tum    (0.3, 0.4): 0.5 everywhere
///   default/streams.json      two topics
inline void make_synthetic_run(const fs::path& run, const std::string& scenario = "paper_fr1",
                               bool with_split = true) {
  const fs::path s = run / scenario;
  const time::Ns gt_period = 5'000'000, fix_period = 40'000'000;
  write_track(s / "ground_truth.tum", gt_period, [](time::Ns) { return Eigen::Vector3d::Zero(); });
  write_track(s / "ground_truth_antenna.tum", gt_period, [](time::Ns) { return Eigen::Vector3d(0, 0, 1); });
  write_track(s / "default" / "ue_fix.tum", fix_period, [](time::Ns) { return Eigen::Vector3d(0, 0.1, 1); });
  write_track(s / "default" / "localization.tum", gt_period, [](time::Ns t) {
    return t < kSplitNs ? Eigen::Vector3d(0.1, 0, 0) : Eigen::Vector3d(0, 0.3, 0);
  });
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
  std::ofstream(s / "default" / "streams.json")
      << R"({"schema": "nr5g-sam/streams/1", "topics": {"nr5g/imu": {"samples": 2000, "rate_hz": 200.0, )"
         R"("seq_gaps": 3, "seq_out_of_order": 0, "stamp_out_of_order": 0}, "nr5g/localization": {"samples": 2001, )"
         R"("rate_hz": 200.0, "seq_gaps": 0, "seq_out_of_order": 0, "stamp_out_of_order": 0, )"
         R"("latency_ms": {"samples": 2001, "p50": 1.25, "p99": 4.5, "max": 9.75, "mean": 1.5}}}})";
}

}  // namespace nr5g::eval::test
