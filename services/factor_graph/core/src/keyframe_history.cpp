#include "nr5g/factor_graph/keyframe_history.hpp"

#include <cstdio>

#include <Eigen/Geometry>

namespace nr5g::factor_graph {

std::vector<KeyframeState> KeyframeHistory::with(const std::vector<KeyframeState>& window) const {
  std::vector<KeyframeState> out = states_;
  out.insert(out.end(), window.begin(), window.end());
  return out;
}

bool KeyframeHistory::write_tum(const std::string& path, const std::vector<KeyframeState>& window) const {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return false;
  for (const KeyframeState& s : with(window)) {
    const Eigen::Quaterniond q(s.x.R_BtoW);
    std::fprintf(f, "%.9f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", time::to_sec(s.stamp_ns), s.x.p_BinW.x(),
                 s.x.p_BinW.y(), s.x.p_BinW.z(), q.x(), q.y(), q.z(), q.w());
  }
  return std::fclose(f) == 0;
}

}  // namespace nr5g::factor_graph
