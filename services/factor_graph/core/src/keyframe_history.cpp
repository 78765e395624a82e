#include "nr5g/factor_graph/keyframe_history.hpp"

#include <cstdio>

#include <Eigen/Geometry>

namespace nr5g::factor_graph {

namespace {

SmoothedPose pose_of(const KeyframeState& s) { return {s.stamp_ns, s.x.p_BinW, Eigen::Quaterniond(s.x.R_BtoW)}; }

}  // namespace

void KeyframeHistory::add(const KeyframeState& s) { poses_.push_back(pose_of(s)); }

std::vector<SmoothedPose> KeyframeHistory::with(const std::vector<KeyframeState>& window) const {
  std::vector<SmoothedPose> out = poses_;
  for (const KeyframeState& s : window) out.push_back(pose_of(s));
  return out;
}

bool KeyframeHistory::write_tum(const std::string& path, const std::vector<KeyframeState>& window) const {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return false;
  for (const SmoothedPose& s : with(window)) {
    const Eigen::Quaterniond& q = s.q_BtoW;
    std::fprintf(f, "%.9f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", time::to_sec(s.stamp_ns), s.p_BinW.x(), s.p_BinW.y(),
                 s.p_BinW.z(), q.x(), q.y(), q.z(), q.w());
  }
  return std::fclose(f) == 0;
}

}  // namespace nr5g::factor_graph
