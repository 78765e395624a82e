// rem_mapper core: the paper's Back-End Block (sec. 3.4) without DDS.
//
//  * RadioMap: one Radio Environment Map layer per gNB (paper Eq. 15) over a
//    grid; the global REM M (Eq. 16) is the stack of layers. Each layer is the
//    deterministic link-budget model of the UE's RSSI (the prior) plus a
//    residual field learnt from measurements (IDW or kriging).
//  * RemMapper: the BEB. Buffers the FEB localization, solves an RSSI
//    position per 5G epoch (before the epoch is mapped: no self-fit), places
//    the epoch's RSSI vector (Eq. 14) in the map.
//
// Frames and units: docs/conventions.md (W world ENU, B base, A UE antenna,
// SI, dBm, int64 ns). Design, maths, config keys and file formats:
// docs/rem_mapper.md. Not thread-safe: the caller serialises every call
// (the service shell holds one mutex).
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "nr5g/common/config.hpp"
#include "nr5g/common/time.hpp"
#include "nr5g/nav/ekf.hpp"
#include "nr5g/nav/replay_ekf.hpp"
#include "nr5g/nav/samples.hpp"
#include "nr5g/radio/cells.hpp"
#include "nr5g/radio/path_loss.hpp"
#include "nr5g/rem_mapper/rem_config.hpp"

namespace nr5g::rem_mapper {

enum class Reject { None, NotFinite, OutOfRange, UnknownGnb, OutsideArea };
const char* to_string(Reject);

struct Counters {
  uint64_t accepted = 0;
  uint64_t not_finite = 0;
  uint64_t out_of_range = 0;
  uint64_t unknown_gnb = 0;
  uint64_t outside_area = 0;
  uint64_t solves = 0;
  uint64_t solve_failures = 0;
  uint64_t no_pose = 0;  ///< epochs without a localization within max_pose_gap_s (not mapped)
  std::string summary() const;
};

struct GridSpec {
  double origin_x_m = 0.0, origin_y_m = 0.0;  ///< lower-left corner of cell (0, 0)
  double resolution_m = 5.0;
  uint32_t width = 0, height = 0;  ///< cells along x, y
  uint32_t tile_cells = 64;
  uint32_t tiles_x() const { return (width + tile_cells - 1) / tile_cells; }
  uint32_t tiles_y() const { return (height + tile_cells - 1) / tile_cells; }
  uint32_t n_tiles() const { return tiles_x() * tiles_y(); }
  uint32_t n_cells() const { return width * height; }
  /// Centre of cell (ix, iy).
  double cell_x_m(uint32_t ix) const { return origin_x_m + (ix + 0.5) * resolution_m; }
  double cell_y_m(uint32_t iy) const { return origin_y_m + (iy + 0.5) * resolution_m; }
  bool contains(double x_m, double y_m) const;
};

/// One tile of one layer, row-major (index (y - y0) * width + (x - x0)),
/// x0/y0/width/height in cells.
struct TileView {
  uint32_t layer_gnb_id = 0, tile_index = 0, x0 = 0, y0 = 0, width = 0, height = 0;
  std::vector<float> mean_dbm, var_db2;
  std::vector<uint16_t> count;  ///< measurements in the cell, saturating at 65535
};

class RadioMap {
 public:
  RadioMap(const RemConfig&, const radio::RadioConfig&, const std::vector<radio::CellConfig>&);
  ~RadioMap();
  RadioMap(RadioMap&&) noexcept;
  RadioMap& operator=(RadioMap&&) noexcept;

  /// Value checks only (finite, range, known gNB); no position check.
  Reject check(uint32_t gnb_id, double rssi_dbm) const;
  /// One measurement at the antenna position p_AinW (z ignored: the map is 2D
  /// at ue_height_m). Rejected samples are counted and change nothing.
  Reject add(uint32_t gnb_id, const Eigen::Vector3d& p_AinW, double rssi_dbm);
  /// Interpolated mean (dBm) of the RSSI at (x, y): prior model there plus
  /// the bilinear residual; var_db2: the residual's variance (no measurement
  /// noise). Outside the grid: the prior with the prior variance. NaN for an
  /// unknown gNB.
  double predict_dbm(uint32_t gnb_id, double x_m, double y_m, double* var_db2 = nullptr) const;
  /// The prior alone (deterministic link-budget model of the RSSI).
  double model_dbm(uint32_t gnb_id, double x_m, double y_m) const;
  /// Prior variance of a layer (sigma_SF^2).
  double prior_var_db2(uint32_t gnb_id) const;

  const GridSpec& grid() const;
  std::vector<uint32_t> gnb_ids() const;  ///< ascending: the layer order of M
  uint64_t version() const;               ///< bumps on every accepted measurement or load
  const RemConfig& config() const;

  std::vector<std::pair<uint32_t, uint32_t>> take_dirty_tiles();  ///< (gnb_id, tile) changed since last call
  std::vector<std::pair<uint32_t, uint32_t>> all_tiles() const;
  TileView tile(uint32_t gnb_id, uint32_t tile_index) const;
  /// Per-cell access (export, tests): mean dBm, residual variance dB^2, count.
  double cell_mean_dbm(uint32_t gnb_id, uint32_t ix, uint32_t iy, double* var_db2 = nullptr,
                       uint32_t* count = nullptr) const;
  /// Cells holding measurements, all layers.
  std::size_t measured_cells() const;

  /// Atomic: writes path.part, fsyncs, renames. Only measured cells are stored.
  /// save() = write_map_file(path, serialize()).
  bool save(const std::string& path, std::string* error) const;
  /// The file's bytes (fast: a copy of the measured cells). A service takes
  /// them under its lock and writes them outside it: an fsync can take
  /// seconds on a busy disk, and nothing may wait for it.
  std::string serialize() const;
  /// Replaces this map's content with the file's; false + message when the
  /// file does not belong to this grid/cells/config, or is corrupt/truncated
  /// (the map is then unchanged).
  bool load(const std::string& path, std::string* error);

  const Counters& counters() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct RssiSample {
  uint32_t gnb_id = 0;
  double rssi_dbm = 0.0;
};
struct RssiEpoch {
  time::Ns stamp_ns = 0;
  std::vector<RssiSample> rss;
};
/// The RSSI pose: position of the base B in W; cov 3x3 (x, y from the
/// solver, z from the FEB with z_variance_m2); fitness_db the RMS misfit
/// (dB) between the measured RSSI and the REM at the solution.
struct RssiFix {
  bool ok = false;
  time::Ns stamp_ns = 0;
  Eigen::Vector3d p_BinW = Eigen::Vector3d::Zero();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Identity();
  double fitness_db = 0.0;
  uint32_t n_gnbs = 0;
};

/// A 2D antenna-position solution of one RSSI vector (both solvers).
struct Solution2d {
  bool ok = false;
  Eigen::Vector2d p_AinW = Eigen::Vector2d::Zero();
  Eigen::Matrix2d cov = Eigen::Matrix2d::Identity();
  double fitness_db = 0.0;  ///< RMS misfit at p (dB)
  uint32_t n_gnbs = 0;
};
/// default: exhaustive discrete posterior over the R_s disc (bilinear REM,
/// per-gNB weight 1/(sigma^2 + var_cell), uniform prior); mean and covariance.
Solution2d solve_disc(const RadioMap&, const std::vector<RssiSample>&, const Eigen::Vector2d& centre, const RemConfig&);
/// paper: the GA minimising the RMS misfit in the R_s disc (box + radial
/// projection); covariance from the REM's Fisher information plus the disc.
Solution2d solve_ga(const RadioMap&, const std::vector<RssiSample>&, const Eigen::Vector2d& centre, const RemConfig&,
                    std::mt19937_64& rng);

/// The BEB: owns the map, the solver and (paper) the smoothing EKF.
class RemMapper {
 public:
  RemMapper(const RemConfig&, const radio::RadioConfig&, const std::vector<radio::CellConfig>&,
            const nav::EkfConfig& ekf, Eigen::Vector3d p_AinB, uint64_t seed);
  /// FEB estimate (nr5g/localization). Kept pose_buffer_s; out-of-order stamps dropped.
  void add_localization(time::Ns stamp, const Eigen::Vector3d& p_BinW, const Eigen::Quaterniond& q_BtoW);
  void add_imu(const nav::ImuSample&);  ///< paper smoothing EKF
  void add_odom(const nav::OdomSample&);
  /// One 5G epoch's RSSI vector: the pose at the epoch stamp (interpolated
  /// between the bracketing localizations; else the nearest within
  /// max_pose_gap_s; else the epoch is counted no_pose and dropped), solve
  /// (default: every epoch; paper: at rssi_pose_hz), then map. Returns the
  /// RSSI pose to publish, if any.
  std::optional<RssiFix> add_epoch(const RssiEpoch&);
  RadioMap& map();
  const RadioMap& map() const;
  const Counters& counters() const;  ///< the map's rejections plus solves
  const RemConfig& config() const { return cfg_; }

 private:
  struct Pose {
    time::Ns stamp_ns;
    Eigen::Vector3d p_BinW;
    Eigen::Quaterniond q_BtoW;
  };
  bool pose_at(time::Ns t, Pose* out) const;

  RemConfig cfg_;
  RadioMap map_;
  /// The smoothing EKF; GA fixes that come late (the solve is slow, the
  /// IMU runs ahead) are applied at their stamp (ReplayEkf).
  nav::ReplayEkf ekf_;
  Eigen::Vector3d p_AinB_;
  std::mt19937_64 rng_;
  std::deque<Pose> poses_;
  time::Ns last_solve_ns_ = 0;
  bool solved_once_ = false;
  mutable Counters counters_;
};

/// Writes rem_gnb<ID>.csv (x_m,y_m,mean_dbm,var_db2,count) per layer and
/// rem_global.csv (x_m,y_m,rss_<id1>,...,rss_<idk>: paper Eq. 16) into dir
/// (created if missing); '#' header lines, numpy.loadtxt(delimiter=',').
bool write_rem_exports(const RadioMap&, const std::string& dir, std::string* error);

/// Writes `bytes` to `path` atomically (path.part, fsync, rename, fsync the
/// directory); false + message on any failure (the old file is then intact).
bool write_map_file(const std::string& path, const std::string& bytes, std::string* error);

}  // namespace nr5g::rem_mapper
