#include "nr5g/ue_receiver/fix_quality.hpp"

#include <cmath>

#include "nr5g/radio/bounds.hpp"

namespace nr5g::ue_receiver {

FixQuality fix_quality(const FixResult& result, const std::vector<radio::CellConfig>& cells, bool tdoa) {
  FixQuality q;
  std::vector<Eigen::Vector3d> p_GinW;
  double sum2 = 0.0;
  for (const auto& r : result.ranges) {
    if (r.reason != RejectReason::None) continue;
    for (const auto& c : cells)
      if (c.gnb_id == r.gnb_id) {
        const double predicted = (result.fix.p_UinW - c.p_GinW).norm() + (tdoa ? result.fix.clock_bias_m : 0.0);
        sum2 += (r.range_m - predicted) * (r.range_m - predicted);
        p_GinW.push_back(c.p_GinW);
      }
  }
  q.n_used = p_GinW.size();
  if (q.n_used == 0) return q;
  q.residual_rms_m = std::sqrt(sum2 / static_cast<double>(q.n_used));
  if (q.n_used >= 3) q.hdop = radio::dilution_of_precision(p_GinW, result.fix.p_UinW, tdoa).hdop;
  return q;
}

}  // namespace nr5g::ue_receiver
