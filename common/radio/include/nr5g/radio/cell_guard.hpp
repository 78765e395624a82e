// Cell announcements that move a known gNB (docs/topics.md, "Cell
// versions"). The first announcement of a gNB is taken; a later one at the
// same position (within tolerance_m) is a repeat; one that moves it is
// taken only with a higher version than the one known, else refused: one
// latched nr5g/cell_info must not shift every fix for the rest of a run.
// Also refused: a non-finite position. No DDS; the shells call check()
// before they hand the cell to their node.
#pragma once

#include <cstdint>
#include <map>

#include <Eigen/Core>

namespace nr5g::radio {

enum class CellVerdict : uint8_t {
  New,        ///< first announcement of this gNB: taken
  Repeat,     ///< same position (within tolerance): taken
  Moved,      ///< a higher version moves it: taken
  Refused,    ///< moved without a higher version: refused ("cell_moved")
  NonFinite,  ///< position not finite: refused ("non_finite")
};
constexpr bool taken(CellVerdict v) {
  return v == CellVerdict::New || v == CellVerdict::Repeat || v == CellVerdict::Moved;
}
/// The reason name in nr5g/status ("cell_moved", "non_finite"; the taken ones: "cell_new", ...).
const char* to_string(CellVerdict v);

struct CellCheck {
  CellVerdict verdict;
  double moved_m = 0.0;        ///< distance from the known position (0 for New)
  uint32_t known_version = 0;  ///< the version known before (New: 0)
};

class CellGuard {
 public:
  explicit CellGuard(double tolerance_m = 0.01) : tolerance_m_(tolerance_m) {}
  /// The verdict on an announcement; a taken one becomes the known one.
  CellCheck check(uint32_t gnb_id, const Eigen::Vector3d& p_GinW, uint32_t version);
  std::size_t known() const { return known_.size(); }

 private:
  struct Known {
    Eigen::Vector3d p;
    uint32_t version;
  };
  double tolerance_m_;
  std::map<uint32_t, Known> known_;
};

}  // namespace nr5g::radio
