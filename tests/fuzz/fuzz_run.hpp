// The harnesses that run a service's node: its configuration (fuzz_util.cpp).
#pragma once

#include <string>

#include "fuzz_util.hpp"
#include "nr5g/nav/measurements.hpp"
#include "nr5g/pipeline/run_config.hpp"

namespace nr5g::fuzz {

/// Quiet logs (the guards log every refusal) and one configuration per
/// scenario/profile, loaded once per process.
const pipeline::RunConfig& run_config(const std::string& scenario, const std::string& profile);

/// A pose the estimators publish: finite everywhere, a unit quaternion.
inline bool finite_pose(const nav::PoseWithCov& p) {
  return finite(p.p_BinW) && finite(p.v_BinW) && finite(p.q_BtoW.coeffs()) && std::abs(p.q_BtoW.norm() - 1.0) < 1e-6 &&
         finite(p.cov_p_theta) && finite(p.cov_v);
}

}  // namespace nr5g::fuzz
