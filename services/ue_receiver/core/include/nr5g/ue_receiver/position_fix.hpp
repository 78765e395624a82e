// Multilateration inputs and outputs shared by the least-squares and the
// genetic solvers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace nr5g::ue_receiver {

/// One range (pseudorange in TDoA mode) to a gNB antenna at p_GinW.
struct RangeMeasurement {
  uint32_t gnb_id = 0;
  Eigen::Vector3d p_GinW = Eigen::Vector3d::Zero();
  double range_m = 0.0;
  double sigma_m = 1.0;
};

enum class RangeModel {
  Toa,   // ranges absolute: the paper's synchronised network and UE
  Tdoa,  // common unknown UE clock bias b (metres) solved with the position
};

struct PositionFix {
  bool ok = false;
  Eigen::Vector3d p_UinW = Eigen::Vector3d::Zero();  // UE antenna position
  Eigen::Matrix3d cov_p_m2 = Eigen::Matrix3d::Identity();
  double clock_bias_m = 0.0;       // TDoA only
  double clock_bias_var_m2 = 0.0;  // TDoA only
  double cost = 0.0;               // final cost (LS: ½Σ(ρ(r/σ)²); GA: fitness Σ r²)
  int iterations = 0;              // LS iterations or GA generations
  std::size_t n_used = 0;
};

}  // namespace nr5g::ue_receiver
