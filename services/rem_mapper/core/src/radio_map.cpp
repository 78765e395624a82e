// RadioMap: per-gNB REM layers (paper Eq. 15), prior + interpolated residual.
// Maths: docs/rem_mapper.md ("Map model").
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "nr5g/radio/link_budget.hpp"
#include "nr5g/radio/path_loss.hpp"
#include "nr5g/radio/prs.hpp"
#include "radio_map_impl.hpp"

namespace nr5g::rem_mapper {

const char* to_string(Reject r) {
  switch (r) {
    case Reject::None:
      return "none";
    case Reject::NotFinite:
      return "not_finite";
    case Reject::OutOfRange:
      return "out_of_range";
    case Reject::UnknownGnb:
      return "unknown_gnb";
    case Reject::OutsideArea:
      return "outside_area";
  }
  return "?";
}

std::string Counters::summary() const {
  std::ostringstream s;
  s << "accepted " << accepted << ", rejected: not_finite " << not_finite << ", out_of_range " << out_of_range
    << ", unknown_gnb " << unknown_gnb << ", outside_area " << outside_area << "; solves " << solves << " (failed "
    << solve_failures << "), no_pose " << no_pose;
  return s.str();
}

bool GridSpec::contains(double x_m, double y_m) const {
  return x_m >= origin_x_m && y_m >= origin_y_m && x_m < origin_x_m + width * resolution_m &&
         y_m < origin_y_m + height * resolution_m;
}

// ---------------------------------------------------------------- Impl

int RadioMap::Impl::layer_of(uint32_t gnb_id) const {
  for (std::size_t i = 0; i < layers.size(); ++i)
    if (layers[i].cell.gnb_id == gnb_id) return static_cast<int>(i);
  return -1;
}

double RadioMap::Impl::model_dbm(const Layer& l, double x_m, double y_m) const {
  // The deterministic part of gnb_emulator's RSSI: link budget with this
  // mapper's path-loss model, all multipath taps' mean power, plus noise.
  const double d2d = std::hypot(x_m - l.cell.p_GinW.x(), y_m - l.cell.p_GinW.y());
  const double pl =
      radio::path_loss_db(cfg.path_loss, d2d, l.cell.p_GinW.z(), cfg.ue_height_m, radio.numerology.carrier_hz, cfg.rma);
  const radio::LinkResult link = radio::evaluate_link(l.lb, pl, radio.numerology, n_re);
  return radio::linear_to_db(radio::db_to_linear(link.rx_power_dbm) * cfg.tap_power_linear + l.noise_mw);
}

double RadioMap::Impl::influence_radius_m() const {
  return cfg.interpolator == Interpolator::Kriging ? cfg.kriging_radius_m : cfg.idw_radius_m;
}

void RadioMap::Impl::refresh(const Layer& l, uint32_t index) const {
  if (!l.stale[index]) return;
  l.stale[index] = 0;
  const int64_t w = grid.width, h = grid.height;
  const int64_t ix = index % grid.width, iy = index / grid.width;
  const double res = grid.resolution_m;
  const double radius = influence_radius_m();
  const int64_t r = static_cast<int64_t>(std::ceil(radius / res));

  // Neighbours: (distance, measured index), sorted by distance then cell
  // index, so the result does not depend on the gather order. The squared
  // distance in cells orders them exactly as the distance does.
  struct Nb {
    double d;
    int64_t d2;  ///< squared distance in cells
    uint32_t k;  ///< index into measured
  };
  thread_local std::vector<Nb> nb;
  nb.clear();
  nb.reserve(l.measured.size());
  auto consider = [&](uint32_t k) {
    const MeasuredCell& m = l.measured[k];
    const int64_t dx = static_cast<int64_t>(m.index % grid.width) - ix;
    const int64_t dy = static_cast<int64_t>(m.index / grid.width) - iy;
    const int64_t d2 = dx * dx + dy * dy;
    const double d = res * std::sqrt(static_cast<double>(d2));
    if (d <= radius) nb.push_back({d, d2, k});
  };
  const int64_t area = (2 * r + 1) * (2 * r + 1);
  if (static_cast<int64_t>(l.measured.size()) < area) {
    for (uint32_t k = 0; k < l.measured.size(); ++k) consider(k);
  } else {
    for (int64_t y = std::max<int64_t>(0, iy - r); y <= std::min(h - 1, iy + r); ++y)
      for (int64_t x = std::max<int64_t>(0, ix - r); x <= std::min(w - 1, ix + r); ++x) {
        const int32_t s = l.slot[static_cast<std::size_t>(y * w + x)];
        if (s >= 0) consider(static_cast<uint32_t>(s));
      }
  }
  const auto closer = [&](const Nb& a, const Nb& b) {
    return a.d2 < b.d2 || (a.d2 == b.d2 && l.measured[a.k].index < l.measured[b.k].index);
  };

  const double s2 = l.sigma2_db2;
  const double n2 = cfg.rssi_sigma_db * cfg.rssi_sigma_db;
  double resid = 0.0, var = s2;
  if (!nb.empty() && cfg.interpolator == Interpolator::Kriging) {
    // Simple kriging of the residual (zero mean: the prior is the model),
    // exponential covariance s2 exp(-d/L), nugget sigma_n^2 / n per cell mean.
    // Only the nearest m take part, so only they need ordering.
    const std::size_t m = std::min<std::size_t>(nb.size(), cfg.kriging_neighbours);
    const auto mid = nb.begin() + static_cast<std::ptrdiff_t>(m);
    if (mid != nb.end()) std::nth_element(nb.begin(), mid, nb.end(), closer);
    std::sort(nb.begin(), mid, closer);
    thread_local Eigen::MatrixXd C;
    thread_local Eigen::VectorXd k, z;
    thread_local Eigen::LLT<Eigen::MatrixXd> llt;
    C.resize(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(m));
    k.resize(static_cast<Eigen::Index>(m));
    z.resize(static_cast<Eigen::Index>(m));
    for (std::size_t a = 0; a < m; ++a) {
      const MeasuredCell& ca = l.measured[nb[a].k];
      k(static_cast<Eigen::Index>(a)) = l.cov_by_d2[static_cast<std::size_t>(nb[a].d2)];
      z(static_cast<Eigen::Index>(a)) = ca.sum_residual_db / ca.count;
      for (std::size_t b = 0; b <= a; ++b) {
        const MeasuredCell& cb = l.measured[nb[b].k];
        const int64_t dx = static_cast<int64_t>(ca.index % grid.width) - static_cast<int64_t>(cb.index % grid.width);
        const int64_t dy = static_cast<int64_t>(ca.index / grid.width) - static_cast<int64_t>(cb.index / grid.width);
        double c = l.cov_by_d2[static_cast<std::size_t>(dx * dx + dy * dy)];
        if (a == b) c += n2 / ca.count;
        C(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) = c;
        C(static_cast<Eigen::Index>(b), static_cast<Eigen::Index>(a)) = c;
      }
    }
    llt.compute(C);
    if (llt.info() == Eigen::Success) {
      const Eigen::VectorXd wk = llt.solve(k);
      resid = wk.dot(z);
      var = std::max(s2 - k.dot(wk), 1e-6 * s2);
    }
  } else if (!nb.empty()) {
    std::sort(nb.begin(), nb.end(), closer);
    // IDW of the residual (the paper's reference interpolator); the prior
    // takes part as a residual-0 sample at idw_prior_distance_m, so the map
    // falls back to the model away from data. The variance is a heuristic:
    // sigma_SF^2 times the larger of the prior's weight share and
    // 1 - exp(-2 d_min / L) (the conditional variance of an exponential
    // process given one point at the nearest datum's distance d_min), plus
    // the weighted measurement noise.
    const double w0 = std::pow(cfg.idw_prior_distance_m, -cfg.idw_power);
    double sw = w0, swz = 0.0, sw2n = 0.0;
    for (const Nb& n : nb) {
      const double d = n.d;
      const MeasuredCell& c = l.measured[n.k];
      const double wi = std::pow(std::max(d, 0.5 * res), -cfg.idw_power);
      sw += wi;
      swz += wi * (c.sum_residual_db / c.count);
      sw2n += wi * wi * n2 / c.count;
    }
    resid = swz / sw;
    const double share = std::max(w0 / sw, 1.0 - std::exp(-2.0 * nb.front().d / l.corr_m));
    var = s2 * share + sw2n / (sw * sw);
  }
  l.resid_db[index] = resid;
  l.var_db2[index] = var;
}

void RadioMap::Impl::add_to_cell(Layer& l, uint32_t index, uint32_t count, double sum) {
  int32_t& s = l.slot[index];
  if (s < 0) {
    s = static_cast<int32_t>(l.measured.size());
    MeasuredCell m;
    m.index = index;
    l.measured.push_back(m);
  }
  MeasuredCell& m = l.measured[static_cast<std::size_t>(s)];
  m.count =
      count > std::numeric_limits<uint32_t>::max() - m.count ? std::numeric_limits<uint32_t>::max() : m.count + count;
  m.sum_residual_db += sum;
  // Every cell whose neighbourhood may contain this one is stale (a square,
  // a superset of the circle), and so are the tiles it touches.
  const int64_t w = grid.width, h = grid.height;
  const int64_t ix = index % grid.width, iy = index / grid.width;
  const int64_t r = static_cast<int64_t>(std::ceil(influence_radius_m() / grid.resolution_m));
  const int64_t x0 = std::max<int64_t>(0, ix - r), x1 = std::min(w - 1, ix + r);
  const int64_t y0 = std::max<int64_t>(0, iy - r), y1 = std::min(h - 1, iy + r);
  for (int64_t y = y0; y <= y1; ++y)
    std::fill(l.stale.begin() + y * w + x0, l.stale.begin() + y * w + x1 + 1, uint8_t{1});
  const int64_t tc = grid.tile_cells, tx = grid.tiles_x();
  for (int64_t ty = y0 / tc; ty <= y1 / tc; ++ty)
    for (int64_t t = x0 / tc; t <= x1 / tc; ++t) l.tile_dirty[static_cast<std::size_t>(ty * tx + t)] = 1;
}

void RadioMap::Impl::reset_layers() {
  for (Layer& l : layers) {
    std::fill(l.resid_db.begin(), l.resid_db.end(), 0.0);
    std::fill(l.var_db2.begin(), l.var_db2.end(), l.sigma2_db2);
    std::fill(l.stale.begin(), l.stale.end(), uint8_t{0});
    std::fill(l.slot.begin(), l.slot.end(), -1);
    l.measured.clear();
    std::fill(l.tile_dirty.begin(), l.tile_dirty.end(), uint8_t{1});
  }
}

// ---------------------------------------------------------------- RadioMap

RadioMap::RadioMap(const RemConfig& cfg, const radio::RadioConfig& radio, const std::vector<radio::CellConfig>& cells)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.cfg = cfg;
  m.radio = radio;
  m.n_re = radio::prs_re_count(radio.prs);
  if (cells.empty()) throw std::invalid_argument("rem_mapper: no cells");
  if (!(cfg.resolution_m > 0.0)) throw std::invalid_argument("rem_mapper: resolution_m must be > 0");
  if (cfg.tile_cells == 0 || cfg.tile_cells * cfg.tile_cells > 4096)
    throw std::invalid_argument("rem_mapper: tile_cells^2 must be in 1..4096 (MAX_TILE_CELLS)");

  double x0 = cfg.area_m[0], x1 = cfg.area_m[1], y0 = cfg.area_m[2], y1 = cfg.area_m[3];
  if (cfg.area_auto) {
    x0 = cfg.field_m[0];
    x1 = cfg.field_m[1];
    y0 = cfg.field_m[2];
    y1 = cfg.field_m[3];
    for (const radio::CellConfig& c : cells) {
      x0 = std::min(x0, c.p_GinW.x());
      x1 = std::max(x1, c.p_GinW.x());
      y0 = std::min(y0, c.p_GinW.y());
      y1 = std::max(y1, c.p_GinW.y());
    }
    x0 -= cfg.margin_m;
    x1 += cfg.margin_m;
    y0 -= cfg.margin_m;
    y1 += cfg.margin_m;
  }
  const double wd = std::ceil((x1 - x0) / cfg.resolution_m - 1e-9);
  const double hd = std::ceil((y1 - y0) / cfg.resolution_m - 1e-9);
  if (!(wd >= 1 && hd >= 1 && wd * hd <= 64e6))
    throw std::invalid_argument("rem_mapper: grid of " + std::to_string(wd) + " x " + std::to_string(hd) +
                                " cells (need 1..64e6 cells: check area and resolution_m)");
  m.grid.origin_x_m = x0;
  m.grid.origin_y_m = y0;
  m.grid.resolution_m = cfg.resolution_m;
  m.grid.width = static_cast<uint32_t>(wd);
  m.grid.height = static_cast<uint32_t>(hd);
  m.grid.tile_cells = cfg.tile_cells;

  std::vector<radio::CellConfig> sorted = cells;
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.gnb_id < b.gnb_id; });
  for (std::size_t i = 1; i < sorted.size(); ++i)
    if (sorted[i].gnb_id == sorted[i - 1].gnb_id)
      throw std::invalid_argument("rem_mapper: duplicate gNB id " + std::to_string(sorted[i].gnb_id));
  const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
  const std::size_t n = m.grid.n_cells();
  for (const radio::CellConfig& c : sorted) {
    Layer l;
    l.cell = c;
    l.lb = radio.link;
    l.lb.tx_power_dbm = c.tx_power_dbm;
    l.lb.tx_antenna_gain_dbi = c.antenna_gain_dbi;
    l.noise_mw = radio::db_to_linear(radio::evaluate_link(l.lb, 100.0, radio.numerology, m.n_re).noise_power_dbm);
    const double d_c = std::max(10.0, std::hypot(cx - c.p_GinW.x(), cy - c.p_GinW.y()));
    const double sigma =
        cfg.kriging_sigma_db > 0.0
            ? cfg.kriging_sigma_db
            : radio::shadow_sigma_db(cfg.path_loss, d_c, c.p_GinW.z(), cfg.ue_height_m, radio.numerology.carrier_hz);
    l.sigma2_db2 = sigma * sigma;
    l.corr_m = cfg.kriging_correlation_m > 0.0 ? cfg.kriging_correlation_m : radio::shadow_correlation_m(cfg.path_loss);
    if (cfg.interpolator == Interpolator::Kriging) {
      // The kriging covariance s2 exp(-d / L) by squared cell distance d2:
      // two cells within the influence radius r (cells) of one query cell
      // are at most 2r apart per axis.
      const int64_t r = static_cast<int64_t>(std::ceil(m.influence_radius_m() / m.grid.resolution_m));
      const int64_t span = 2 * r + 1;
      l.cov_by_d2.resize(static_cast<std::size_t>(2 * span * span + 1));
      for (std::size_t d2 = 0; d2 < l.cov_by_d2.size(); ++d2)
        l.cov_by_d2[d2] =
            l.sigma2_db2 * std::exp(-(m.grid.resolution_m * std::sqrt(static_cast<double>(d2))) / l.corr_m);
    }
    l.prior_dbm.resize(n);
    for (uint32_t iy = 0; iy < m.grid.height; ++iy)
      for (uint32_t ix = 0; ix < m.grid.width; ++ix)
        l.prior_dbm[std::size_t{iy} * m.grid.width + ix] = m.model_dbm(l, m.grid.cell_x_m(ix), m.grid.cell_y_m(iy));
    l.resid_db.assign(n, 0.0);
    l.var_db2.assign(n, l.sigma2_db2);
    l.stale.assign(n, 0);
    l.slot.assign(n, -1);
    l.tile_dirty.assign(m.grid.n_tiles(), 1);  // everything is new to a subscriber
    m.layers.push_back(std::move(l));
  }
}

RadioMap::~RadioMap() = default;
RadioMap::RadioMap(RadioMap&&) noexcept = default;
RadioMap& RadioMap::operator=(RadioMap&&) noexcept = default;

Reject RadioMap::check(uint32_t gnb_id, double rssi_dbm) const {
  if (!std::isfinite(rssi_dbm)) return Reject::NotFinite;
  if (impl_->layer_of(gnb_id) < 0) return Reject::UnknownGnb;
  if (rssi_dbm < impl_->cfg.rssi_min_dbm || rssi_dbm > impl_->cfg.rssi_max_dbm) return Reject::OutOfRange;
  return Reject::None;
}

Reject RadioMap::add(uint32_t gnb_id, const Eigen::Vector3d& p_AinW, double rssi_dbm) {
  Impl& m = *impl_;
  Reject r = check(gnb_id, rssi_dbm);
  if (r == Reject::None && !(std::isfinite(p_AinW.x()) && std::isfinite(p_AinW.y()))) r = Reject::NotFinite;
  if (r == Reject::None && !m.grid.contains(p_AinW.x(), p_AinW.y())) r = Reject::OutsideArea;
  switch (r) {
    case Reject::NotFinite:
      ++m.counters.not_finite;
      return r;
    case Reject::OutOfRange:
      ++m.counters.out_of_range;
      return r;
    case Reject::UnknownGnb:
      ++m.counters.unknown_gnb;
      return r;
    case Reject::OutsideArea:
      ++m.counters.outside_area;
      return r;
    case Reject::None:
      break;
  }
  Layer& l = m.layers[static_cast<std::size_t>(m.layer_of(gnb_id))];
  const double res = m.grid.resolution_m;
  const uint32_t ix = std::min(m.grid.width - 1, static_cast<uint32_t>((p_AinW.x() - m.grid.origin_x_m) / res));
  const uint32_t iy = std::min(m.grid.height - 1, static_cast<uint32_t>((p_AinW.y() - m.grid.origin_y_m) / res));
  // The measurement's residual against the model at the exact point (the
  // paper's "expanded using the UMa equations": cell c gets
  // rssi + model(c) - model(p) before interpolation).
  const double resid = rssi_dbm - m.model_dbm(l, p_AinW.x(), p_AinW.y());
  m.add_to_cell(l, iy * m.grid.width + ix, 1, resid);
  ++m.counters.accepted;
  ++m.version;
  return Reject::None;
}

double RadioMap::model_dbm(uint32_t gnb_id, double x_m, double y_m) const {
  const int li = impl_->layer_of(gnb_id);
  if (li < 0) return std::numeric_limits<double>::quiet_NaN();
  return impl_->model_dbm(impl_->layers[static_cast<std::size_t>(li)], x_m, y_m);
}

double RadioMap::prior_var_db2(uint32_t gnb_id) const {
  const int li = impl_->layer_of(gnb_id);
  return li < 0 ? std::numeric_limits<double>::quiet_NaN() : impl_->layers[static_cast<std::size_t>(li)].sigma2_db2;
}

double RadioMap::predict_dbm(uint32_t gnb_id, double x_m, double y_m, double* var_db2) const {
  const Impl& m = *impl_;
  const int li = m.layer_of(gnb_id);
  if (li < 0 || !std::isfinite(x_m) || !std::isfinite(y_m)) {
    if (var_db2) *var_db2 = std::numeric_limits<double>::quiet_NaN();
    return std::numeric_limits<double>::quiet_NaN();
  }
  const Layer& l = m.layers[static_cast<std::size_t>(li)];
  const double prior = m.model_dbm(l, x_m, y_m);
  if (!m.grid.contains(x_m, y_m)) {
    if (var_db2) *var_db2 = l.sigma2_db2;
    return prior;
  }
  // Bilinear residual between cell centres (clamped at the border): the
  // steep model is evaluated exactly, only the smooth residual interpolated.
  const double res = m.grid.resolution_m;
  auto axis = [](double u, uint32_t n, uint32_t* i0, double* t) {
    if (n == 1) {
      *i0 = 0;
      *t = 0.0;
      return;
    }
    const double c = std::clamp(u, 0.0, static_cast<double>(n - 1));
    *i0 = std::min(n - 2, static_cast<uint32_t>(c));
    *t = c - *i0;
  };
  uint32_t ix, iy;
  double tx, ty;
  axis((x_m - m.grid.origin_x_m) / res - 0.5, m.grid.width, &ix, &tx);
  axis((y_m - m.grid.origin_y_m) / res - 0.5, m.grid.height, &iy, &ty);
  const uint32_t ix1 = std::min(ix + 1, m.grid.width - 1), iy1 = std::min(iy + 1, m.grid.height - 1);
  const uint32_t w = m.grid.width;
  const uint32_t c00 = iy * w + ix, c10 = iy * w + ix1, c01 = iy1 * w + ix, c11 = iy1 * w + ix1;
  for (uint32_t c : {c00, c10, c01, c11}) m.refresh(l, c);
  auto bil = [&](const std::vector<double>& v) {
    return (1 - ty) * ((1 - tx) * v[c00] + tx * v[c10]) + ty * ((1 - tx) * v[c01] + tx * v[c11]);
  };
  if (var_db2) *var_db2 = bil(l.var_db2);
  return prior + bil(l.resid_db);
}

const GridSpec& RadioMap::grid() const { return impl_->grid; }
std::vector<uint32_t> RadioMap::gnb_ids() const {
  std::vector<uint32_t> ids;
  for (const Layer& l : impl_->layers) ids.push_back(l.cell.gnb_id);
  return ids;
}
uint64_t RadioMap::version() const { return impl_->version; }
const RemConfig& RadioMap::config() const { return impl_->cfg; }
const Counters& RadioMap::counters() const { return impl_->counters; }

std::vector<std::pair<uint32_t, uint32_t>> RadioMap::take_dirty_tiles() {
  std::vector<std::pair<uint32_t, uint32_t>> out;
  for (Layer& l : impl_->layers)
    for (uint32_t t = 0; t < l.tile_dirty.size(); ++t)
      if (l.tile_dirty[t]) {
        out.emplace_back(l.cell.gnb_id, t);
        l.tile_dirty[t] = 0;
      }
  return out;
}

std::vector<std::pair<uint32_t, uint32_t>> RadioMap::all_tiles() const {
  std::vector<std::pair<uint32_t, uint32_t>> out;
  for (const Layer& l : impl_->layers)
    for (uint32_t t = 0; t < impl_->grid.n_tiles(); ++t) out.emplace_back(l.cell.gnb_id, t);
  return out;
}

TileView RadioMap::tile(uint32_t gnb_id, uint32_t tile_index) const {
  const Impl& m = *impl_;
  TileView v;
  const int li = m.layer_of(gnb_id);
  if (li < 0 || tile_index >= m.grid.n_tiles()) return v;  // empty view (width 0)
  const Layer& l = m.layers[static_cast<std::size_t>(li)];
  const uint32_t tc = m.grid.tile_cells;
  v.layer_gnb_id = gnb_id;
  v.tile_index = tile_index;
  v.x0 = (tile_index % m.grid.tiles_x()) * tc;
  v.y0 = (tile_index / m.grid.tiles_x()) * tc;
  v.width = std::min(tc, m.grid.width - v.x0);
  v.height = std::min(tc, m.grid.height - v.y0);
  const std::size_t n = std::size_t{v.width} * v.height;
  v.mean_dbm.resize(n);
  v.var_db2.resize(n);
  v.count.resize(n);
  for (uint32_t y = 0; y < v.height; ++y)
    for (uint32_t x = 0; x < v.width; ++x) {
      const uint32_t c = (v.y0 + y) * m.grid.width + v.x0 + x;
      m.refresh(l, c);
      const std::size_t k = std::size_t{y} * v.width + x;
      v.mean_dbm[k] = static_cast<float>(l.prior_dbm[c] + l.resid_db[c]);
      v.var_db2[k] = static_cast<float>(l.var_db2[c]);
      const int32_t s = l.slot[c];
      v.count[k] =
          s < 0 ? uint16_t{0}
                : static_cast<uint16_t>(std::min<uint32_t>(65535u, l.measured[static_cast<std::size_t>(s)].count));
    }
  return v;
}

double RadioMap::cell_mean_dbm(uint32_t gnb_id, uint32_t ix, uint32_t iy, double* var_db2, uint32_t* count) const {
  const Impl& m = *impl_;
  const int li = m.layer_of(gnb_id);
  if (li < 0 || ix >= m.grid.width || iy >= m.grid.height) return std::numeric_limits<double>::quiet_NaN();
  const Layer& l = m.layers[static_cast<std::size_t>(li)];
  const uint32_t c = iy * m.grid.width + ix;
  m.refresh(l, c);
  if (var_db2) *var_db2 = l.var_db2[c];
  if (count) *count = l.slot[c] < 0 ? 0u : l.measured[static_cast<std::size_t>(l.slot[c])].count;
  return l.prior_dbm[c] + l.resid_db[c];
}

std::size_t RadioMap::measured_cells() const {
  std::size_t n = 0;
  for (const Layer& l : impl_->layers) n += l.measured.size();
  return n;
}

}  // namespace nr5g::rem_mapper
