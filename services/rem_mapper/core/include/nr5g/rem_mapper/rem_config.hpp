// rem_mapper's configuration (the scenario's `rem_mapper` section), apart
// from the map and the mapper (rem_mapper.hpp) so that configuration-only
// code (run_config.hpp) does not compile them. Keys: docs/rem_mapper.md.
#pragma once

#include <cstdint>
#include <string>

#include "nr5g/common/config.hpp"
#include "nr5g/radio/path_loss.hpp"

namespace nr5g::rem_mapper {

enum class Interpolator { Idw, Kriging };
enum class Profile { Default, Paper };
const char* to_string(Interpolator);
const char* to_string(Profile);

struct RemConfig {
  /// The RSSI positioning: Default, the disc posterior at every epoch;
  /// Paper, the GA + smoothing EKF at rssi_pose_hz. Sets no other default.
  Profile profile = Profile::Default;
  // Grid. area_auto: the bounding box of all gNBs and the world field, plus
  // margin_m (the paper's "wider application area including the gNB
  // locations"); otherwise area_m = [x0, x1, y0, y1].
  bool area_auto = true;
  double area_m[4] = {0.0, 0.0, 0.0, 0.0};
  double field_m[4] = {-60.0, 60.0, -45.0, 45.0};  ///< world.field_x_m / field_y_m (auto area)
  double margin_m = 50.0;
  double resolution_m = 5.0;
  uint32_t tile_cells = 64;  ///< tile edge in cells; tile_cells^2 <= 4096 (IDL MAX_TILE_CELLS)
  // Prior: the deterministic model of the RSSI the UE reports.
  radio::PathLossModel path_loss = radio::PathLossModel::Eq13;  ///< the prior's model (rem_mapper.path_loss)
  radio::RmaEnvironment rma;
  double ue_height_m = 1.0;       ///< antenna height above ground for the prior
  double tap_power_linear = 1.0;  ///< 1 + sum of rem_mapper.multipath_taps_db (RSSI sums all taps)
  // Measurements
  double rssi_sigma_db = 2.0;  ///< the RSSI noise the prior assumes (rem_mapper.rssi_sigma_db)
  double rssi_min_dbm = -160.0, rssi_max_dbm = 0.0;
  // Residual interpolation (docs/rem_mapper.md)
  Interpolator interpolator = Interpolator::Kriging;  ///< the scenarios' paper overlay: Idw
  double idw_power = 2.0;
  double idw_radius_m = 50.0;
  double idw_prior_distance_m = 25.0;  ///< the prior acts as a residual-0 sample at this distance
  double kriging_sigma_db = 0.0;       ///< shadowing sigma; 0: radio::shadow_sigma_db of the model
  double kriging_correlation_m = 0.0;  ///< exponential correlation distance; 0: radio::shadow_correlation_m
  double kriging_radius_m = 100.0;     ///< neighbourhood radius
  uint32_t kriging_neighbours = 16;    ///< nearest measured cells used per prediction
  // RSSI positioning
  double search_radius_m = 25.0;  ///< R_s around the FEB estimate
  double grid_step_m =
      2.5;  ///< default solver: disc evaluation step (1.0 m: same RMSE on paper_fr1, 1.87 vs 1.89 m, 25 % slower batch)
  uint32_t min_gnbs = 2;         ///< valid RSSI samples needed for a solve
  uint32_t ga_population = 200;  ///< paper sec. 3.4
  double ga_elite_fraction = 0.05;
  uint32_t ga_generations = 20;
  double ga_crossover_fraction = 0.8;
  double rssi_pose_hz = 3.0;     ///< paper profile: solve (and publish) rate
  double publish_hz = 3.0;       ///< tile publication rate (used by the shell)
  double max_pose_gap_s = 0.1;   ///< epoch vs nearest localization stamp
  double pose_buffer_s = 2.0;    ///< localization history kept
  double z_variance_m2 = 100.0;  ///< the RSSI pose's z variance (z from the FEB)

  /// Canonical "key=value;..." text of everything that shapes the map
  /// (persisted; a file whose text differs is refused, naming the keys).
  std::string fingerprint() const;
};

/// Reads `rem_mapper:` of the scenario root (every key optional,
/// check_unknown on the section; its prior model is its own: path_loss,
/// multipath_taps_db, rssi_sigma_db), plus world.field_x_m/field_y_m and
/// ue.lever_arm_m (defaults only; those sections are not checked here).
/// Never the emulator's channel: or cells:. Throws config::ConfigError
/// naming the key.
RemConfig parse_rem_config(const config::Node& scenario_root);

}  // namespace nr5g::rem_mapper
