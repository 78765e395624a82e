#include "nr5g/gnb_emulator/gnb_emulator.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <stdexcept>

#include <boost/random/normal_distribution.hpp>

#include "nr5g/radio/bounds.hpp"
#include "nr5g/radio/link_budget.hpp"
#include "nr5g/radio/path_loss.hpp"

namespace nr5g::gnb_emulator {
namespace {

uint64_t splitmix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

bool applies(const std::vector<uint32_t>& ids, uint32_t id) {
  return ids.empty() || std::find(ids.begin(), ids.end(), id) != ids.end();
}

}  // namespace

GnbEmulator::GnbEmulator(radio::RadioConfig radio, std::vector<radio::CellConfig> cells, ChannelConfig channel)
    : radio_(std::move(radio)),
      cells_(std::move(cells)),
      channel_(std::move(channel)),
      ue_clock_(channel_.timing.ue_clock, splitmix64(channel_.seed ^ 0xc10cull)) {
  radio::validate(radio_.prs);
  beta_hz_ = radio::rms_bandwidth_hz(radio_.prs, radio_.numerology);
  std::mt19937_64 rng(splitmix64(channel_.seed));
  std::normal_distribution<double> n01(0.0, 1.0);
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    const double sigma = channel_.shadow_sigma_db > 0.0
                             ? channel_.shadow_sigma_db
                             : radio::shadow_sigma_db(channel_.path_loss, 500.0, cells_[i].p_GinW.z(), 1.0,
                                                      radio_.numerology.carrier_hz);
    const double corr = channel_.shadow_correlation_m > 0.0 ? channel_.shadow_correlation_m
                                                            : radio::shadow_correlation_m(channel_.path_loss);
    shadow_.emplace_back(sigma, corr, channel_.shadow_sinusoids,
                         splitmix64(channel_.seed ^ (0x5a5aull + cells_[i].gnb_id)));
    sync_static_s_.push_back(1e-9 * channel_.sync_static_sigma_ns * n01(rng));
    sync_drift_s_.push_back(1e-9 * channel_.sync_drift_sigma_ns * n01(rng));
    sync_last_ns_.push_back(INT64_MIN);
  }
  // TEGs from their own stream: the draws above stay what they were.
  std::mt19937_64 teg_rng(splitmix64(channel_.seed ^ 0x7e6ull));
  for (std::size_t i = 0; i < cells_.size(); ++i)
    tx_teg_s_.push_back(1e-9 * channel_.timing.gnb_tx_teg_sigma_ns * n01(teg_rng));
  rx_teg_s_ = 1e-9 * channel_.timing.ue_rx_teg_sigma_ns * n01(teg_rng);
}

int64_t GnbEmulator::epoch_period_ns() const { return static_cast<int64_t>(std::llround(1e9 / radio_.epoch_hz)); }

double GnbEmulator::sync_error_s(std::size_t i) const { return sync_static_s_.at(i) + sync_drift_s_.at(i); }

const std::vector<radio::PrsRe>& GnbEmulator::reference(std::size_t i, uint32_t slot) {
  auto key = std::make_pair(i, slot);
  auto it = refs_.find(key);
  if (it == refs_.end()) it = refs_.emplace(key, radio::prs_resource_elements(radio_.prs, cells_[i].n_id, slot)).first;
  return it->second;
}

double GnbEmulator::advance_sync(std::size_t i, int64_t stamp_ns, uint64_t epoch_seed) {
  // First-order Gauss-Markov drift: exact discretisation over dt.
  if (channel_.sync_drift_sigma_ns > 0.0 && sync_last_ns_[i] != INT64_MIN) {
    const double dt = std::abs(1e-9 * static_cast<double>(stamp_ns - sync_last_ns_[i]));
    const double phi = std::exp(-dt / channel_.sync_drift_time_constant_s);
    std::mt19937_64 rng(splitmix64(epoch_seed ^ 0xd1f7ull));
    std::normal_distribution<double> n01(0.0, 1.0);
    sync_drift_s_[i] =
        phi * sync_drift_s_[i] + 1e-9 * channel_.sync_drift_sigma_ns * std::sqrt(1.0 - phi * phi) * n01(rng);
  }
  sync_last_ns_[i] = stamp_ns;
  return sync_error_s(i);
}

std::vector<radio::PrsObservation> GnbEmulator::epoch(int64_t epoch_index, int64_t epoch_stamp_ns,
                                                      const Eigen::Vector3d& p_AinW,
                                                      const std::vector<Eigen::Vector3d>* p_AinW_slot) {
  if (p_AinW_slot && p_AinW_slot->size() != cells_.size())
    throw std::invalid_argument("GnbEmulator::epoch: one slot position per cell expected");
  ue_clock_.advance(epoch_stamp_ns);
  std::vector<radio::PrsObservation> out;
  out.reserve(cells_.size());
  for (std::size_t i = 0; i < cells_.size(); ++i)
    if (auto o = observe(i, epoch_index, epoch_stamp_ns, p_AinW_slot ? (*p_AinW_slot)[i] : p_AinW))
      out.push_back(std::move(*o));
  return out;
}

std::optional<radio::PrsObservation> GnbEmulator::observe(std::size_t i, int64_t epoch_index, int64_t epoch_stamp_ns,
                                                          const Eigen::Vector3d& p_AinW) {
  const radio::CellConfig& cell = cells_.at(i);
  const double t_s = 1e-9 * static_cast<double>(epoch_stamp_ns);
  for (const Outage& o : channel_.outages)
    if (t_s >= o.start_s && t_s < o.start_s + o.duration_s && applies(o.gnb_ids, cell.gnb_id)) return std::nullopt;

  const radio::Numerology& num = radio_.numerology;
  const uint64_t seed = splitmix64(channel_.seed ^ splitmix64(static_cast<uint64_t>(epoch_index)) ^
                                   (static_cast<uint64_t>(cell.gnb_id) << 40));
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> uphase(0.0, 2.0 * M_PI);

  radio::PrsObservation obs;
  obs.gnb_id = cell.gnb_id;
  obs.epoch_index = epoch_index;
  obs.stamp_ns = radio::prs_slot_stamp_ns(radio_, cell, epoch_stamp_ns);
  obs.slot = radio::prs_slot(radio_, cell, epoch_stamp_ns);

  // Geometry, delay, loss.
  const double range_m = (p_AinW - cell.p_GinW).norm();
  const double d2d_m = (p_AinW - cell.p_GinW).head<2>().norm();
  double excess_s = 0.0, extra_loss_db = 0.0;
  bool nlos = false;
  for (const NlosZone& z : channel_.nlos_zones)
    if (p_AinW.x() >= z.x_lo_m && p_AinW.x() <= z.x_hi_m && p_AinW.y() >= z.y_lo_m && p_AinW.y() <= z.y_hi_m &&
        applies(z.gnb_ids, cell.gnb_id)) {
      nlos = true;
      excess_s += 1e-9 * z.excess_delay_ns;
      extra_loss_db += z.extra_loss_db;
    }
  const double sync_s = advance_sync(i, obs.stamp_ns, seed);
  // TEGs and the UE clock (zero unless configured; timing_errors.hpp).
  const double clock_s = channel_.timing.ue_clock.enabled() ? ue_clock_.offset_s(obs.stamp_ns) : 0.0;
  const double teg_s = tx_teg_s_[i] + rx_teg_s_;
  const double tau1_s = range_m / radio::kSpeedOfLight_mps + sync_s + excess_s + (teg_s + clock_s);
  const double pl_db =
      radio::path_loss_db(channel_.path_loss, d2d_m, cell.p_GinW.z(), p_AinW.z(), num.carrier_hz, channel_.rma);
  const double sf_db = channel_.shadowing ? shadow_[i].at(p_AinW.x(), p_AinW.y()) : 0.0;
  radio::LinkBudget lb = radio_.link;
  lb.tx_power_dbm = cell.tx_power_dbm;
  lb.tx_antenna_gain_dbi = cell.antenna_gain_dbi;
  const std::size_t n_re = radio::prs_re_count(radio_.prs);
  const radio::LinkResult link = radio::evaluate_link(lb, pl_db, num, n_re, sf_db + extra_loss_db);
  const double snr_re = radio::db_to_linear(link.snr_re_db);

  obs.noise_per_re_dbm = link.noise_per_re_dbm;
  obs.truth.range_m = range_m;
  obs.truth.toa_s = tau1_s;
  obs.truth.sync_error_s = sync_s;
  obs.truth.ue_clock_s = clock_s;
  obs.truth.teg_s = teg_s;
  obs.truth.path_loss_db = pl_db;
  obs.truth.shadow_db = sf_db;
  obs.truth.snr_re_db = link.snr_re_db;
  obs.truth.snr_out_db = link.snr_out_db;
  obs.truth.range_crlb_m = radio::range_crlb_m(beta_hz_, radio::db_to_linear(link.snr_out_db));
  obs.truth.nlos = nlos;

  // Channel taps: the first path (LoS, or the first arrival in an NLoS zone)
  // with a random carrier phase, then Rayleigh taps.
  struct Tap {
    std::complex<double> a;
    double tau_s;
  };
  std::vector<Tap> taps;
  taps.push_back({std::polar(std::sqrt(snr_re), uphase(rng)), tau1_s});
  double tap_power = 1.0;
  for (const MultipathTap& t : channel_.taps) {
    const double p = radio::db_to_linear(t.power_db);
    tap_power += p;
    const std::complex<double> g(n01(rng), n01(rng));
    taps.push_back({std::sqrt(snr_re * p / 2.0) * g, tau1_s + 1e-9 * t.delay_ns});
  }

  // CSI-RS RSSI: signal (all taps) plus noise over the carrier, then the
  // stated measurement noise.
  const double rx_mw = radio::db_to_linear(link.rx_power_dbm) * tap_power + radio::db_to_linear(link.noise_power_dbm);
  obs.rssi_dbm = radio::linear_to_db(rx_mw) + channel_.rssi_noise_db * n01(rng);

  if (channel_.mode == EmulationMode::Measurement) {
    obs.kind = radio::ObservationKind::Measurement;
    const double sigma_s = radio::toa_crlb_s(beta_hz_, radio::db_to_linear(link.snr_out_db));
    obs.toa_s = tau1_s + sigma_s * n01(rng);
    obs.toa_sigma_s = sigma_s;
    return obs;
  }

  obs.kind = radio::ObservationKind::Waveform;
  const std::vector<radio::PrsRe>& ref = reference(i, obs.slot);
  obs.res.resize(ref.size());
  // Channel frequency response per subcarrier, H(k) = Σ a e^{-j2π k Δf τ},
  // by a phasor recursion along k (re-anchored every 64 subcarriers, so the
  // rounding stays ~1e-15) instead of one sincos per RE and tap.
  const double dw = -2.0 * M_PI * num.scs_hz();
  int k_min = ref.empty() ? 0 : ref.front().k, k_max = k_min;
  for (const radio::PrsRe& re : ref) {
    k_min = std::min(k_min, re.k);
    k_max = std::max(k_max, re.k);
  }
  thread_local std::vector<std::complex<double>> h_k;  // index k - k_min
  h_k.assign(static_cast<std::size_t>(k_max - k_min) + 1, std::complex<double>(0.0, 0.0));
  for (const Tap& t : taps) {
    const std::complex<double> step = std::polar(1.0, dw * t.tau_s);
    std::complex<double> ph;
    for (int k = k_min; k <= k_max; ++k) {
      if ((k - k_min) % 64 == 0) ph = std::polar(1.0, dw * k * t.tau_s);
      h_k[static_cast<std::size_t>(k - k_min)] += t.a * ph;
      ph *= step;
    }
  }
  // Unit-variance complex noise per RE; Boost's ziggurat normal is several
  // times faster than std::normal_distribution's polar method here, where
  // the emulator draws two normals per RE.
  boost::random::normal_distribution<double> noise01(0.0, 1.0);
  const double inv_sqrt2 = 1.0 / std::sqrt(2.0);
  for (std::size_t n = 0; n < ref.size(); ++n) {
    const std::complex<double> h = h_k[static_cast<std::size_t>(ref[n].k - k_min)];
    const std::complex<double> r(ref[n].r.real(), ref[n].r.imag());
    const double nr = noise01(rng);
    const double ni = noise01(rng);
    const std::complex<double> y = h * r + std::complex<double>(inv_sqrt2 * nr, inv_sqrt2 * ni);
    obs.res[n] = {static_cast<float>(y.real()), static_cast<float>(y.imag())};
  }
  return obs;
}

}  // namespace nr5g::gnb_emulator
