// RadioMap internals shared by radio_map.cpp and persistence.cpp.
//
// Source of truth per layer: the sparse list of measured cells (count and
// sum of residuals rssi - model(p)). The dense per-cell residual estimate and
// variance are a cache, a pure function of that list (neighbours sorted by
// distance then cell index), recomputed lazily for cells marked stale. Hence
// a reload of the sparse list reproduces every cell bit for bit.
#pragma once

#include <cstdint>
#include <vector>

#include "nr5g/radio/cells.hpp"
#include "nr5g/rem_mapper/rem_mapper.hpp"

namespace nr5g::rem_mapper {

struct MeasuredCell {
  uint32_t index = 0;  ///< iy * width + ix
  uint32_t count = 0;
  double sum_residual_db = 0.0;
};

struct Layer {
  radio::CellConfig cell;
  radio::LinkBudget lb;
  double noise_mw = 0.0;   ///< thermal noise + NF over the carrier (mW)
  double sigma2_db2 = 16;  ///< prior (shadowing) variance
  double corr_m = 37.0;
  std::vector<double> prior_dbm;         ///< model at cell centres
  mutable std::vector<double> resid_db;  ///< cache: residual estimate
  mutable std::vector<double> var_db2;   ///< cache: its variance
  mutable std::vector<uint8_t> stale;
  std::vector<double> cov_by_d2;  ///< kriging: s2 exp(-res sqrt(d2) / L), by squared cell distance
  std::vector<int32_t> slot;      ///< index into measured, or -1
  std::vector<MeasuredCell> measured;
  std::vector<uint8_t> tile_dirty;
};

struct RadioMap::Impl {
  RemConfig cfg;
  radio::RadioConfig radio;
  std::size_t n_re = 0;
  GridSpec grid;
  std::vector<Layer> layers;  ///< ascending gnb_id
  uint64_t version = 0;
  Counters counters;

  int layer_of(uint32_t gnb_id) const;
  double model_dbm(const Layer& l, double x_m, double y_m) const;
  double influence_radius_m() const;
  void refresh(const Layer& l, uint32_t index) const;
  /// Adds `count` samples with this residual sum to a cell; marks stale / dirty.
  void add_to_cell(Layer& l, uint32_t index, uint32_t count, double sum_residual_db);
  void reset_layers();
};

}  // namespace nr5g::rem_mapper
