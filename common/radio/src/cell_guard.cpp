#include "nr5g/radio/cell_guard.hpp"

#include <algorithm>

namespace nr5g::radio {

const char* to_string(CellVerdict v) {
  switch (v) {
    case CellVerdict::New:
      return "cell_new";
    case CellVerdict::Repeat:
      return "cell_repeat";
    case CellVerdict::Moved:
      return "cell_moved_by_version";
    case CellVerdict::Refused:
      return "cell_moved";
    case CellVerdict::NonFinite:
      return "non_finite";
  }
  return "?";
}

CellCheck CellGuard::check(uint32_t gnb_id, const Eigen::Vector3d& p, uint32_t version) {
  if (!p.allFinite()) return {CellVerdict::NonFinite, 0.0, 0};
  auto it = known_.find(gnb_id);
  if (it == known_.end()) {
    known_.emplace(gnb_id, Known{p, version});
    return {CellVerdict::New, 0.0, 0};
  }
  Known& k = it->second;
  const double d = (p - k.p).norm();
  const CellCheck c{d <= tolerance_m_     ? CellVerdict::Repeat
                    : version > k.version ? CellVerdict::Moved
                                          : CellVerdict::Refused,
                    d, k.version};
  if (taken(c.verdict)) {
    k.p = p;
    k.version = std::max(k.version, version);
  }
  return c;
}

}  // namespace nr5g::radio
