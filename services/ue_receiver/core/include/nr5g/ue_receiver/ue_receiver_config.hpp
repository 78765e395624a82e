// ue_receiver's configuration (the scenario's `ue_receiver` section), apart
// from the receiver (ue_receiver.hpp) so that configuration-only code
// (run_config.hpp) does not compile it.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "nr5g/common/config.hpp"
#include "nr5g/nav/nlos_weighting.hpp"
#include "nr5g/ue_receiver/genetic_fix.hpp"
#include "nr5g/ue_receiver/nlos_detector.hpp"
#include "nr5g/ue_receiver/position_fix.hpp"
#include "nr5g/ue_receiver/pru_corrections.hpp"
#include "nr5g/ue_receiver/toa_estimator.hpp"

namespace nr5g::ue_receiver {

enum class Solver { LeastSquares, Genetic };
enum class ZPriorMode { Fixed, LastFix };

struct UeReceiverConfig {
  Solver solver = Solver::LeastSquares;
  ToaEstimatorConfig toa;
  NlosDetectorConfig nlos;
  LeastSquaresConfig ls;
  nav::NlosWeighting nlos_weighting;  // multilateration.nlos_weighting: the NLoS score in the fix
  GeneticConfig ga;
  ZPriorMode z_prior_mode = ZPriorMode::Fixed;
  double z_prior_m = 1.0;  // terrain height + antenna height (flat field)
  Eigen::Vector3d initial_position_m{0.0, 0.0, 1.0};
  int min_gnbs = 3;
  int64_t max_age_ns = 200'000'000;
  int64_t max_future_ns = 5'000'000;
  uint64_t seed = 7;        // GA
  PruCorrectionConfig pru;  // applying a PRU's corrections (off unless enabled)
};

/// Reads `ue_receiver:` from the scenario root; an absent key keeps the
/// member's initialiser above (`toa.method`: first_path,
/// `multilateration.solver`: least_squares; the `paper` profile's overlay in
/// the scenario files sets whole_sample and genetic). Calls check_unknown()
/// on the section.
UeReceiverConfig parse_ue_receiver(const config::Node& root);

}  // namespace nr5g::ue_receiver
