#include "nr5g/gnb_emulator/gnb_emulator.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <stdexcept>
#include <string>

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

// H(k) += Σ_{j<M} a_j e^{jk·dw·τ_j} for k = k_min..k_max by a phasor recursion
// per tap (re-anchored every 64 subcarriers, so the rounding stays ~1e-15),
// the complex products in real arithmetic (the same operations as
// std::complex's, without its NaN-recovery branch), M independent chains.
template <int M>
void accumulate_taps(const ChannelTap* taps, double dw, int k_min, int k_max, std::complex<double>* h) {
  double sr[M], si[M], ar[M], ai[M], pr[M], pi[M];
  for (int j = 0; j < M; ++j) {
    sr[j] = std::cos(dw * taps[j].tau_s);
    si[j] = std::sin(dw * taps[j].tau_s);
    ar[j] = taps[j].a.real();
    ai[j] = taps[j].a.imag();
    pr[j] = pi[j] = 0.0;
  }
  for (int k = k_min; k <= k_max; ++k, ++h) {
    if ((k - k_min) % 64 == 0)
      for (int j = 0; j < M; ++j) {
        pr[j] = std::cos(dw * k * taps[j].tau_s);
        pi[j] = std::sin(dw * k * taps[j].tau_s);
      }
    double hr = h->real(), hi = h->imag();
    for (int j = 0; j < M; ++j) {
      hr += ar[j] * pr[j] - ai[j] * pi[j];
      hi += ar[j] * pi[j] + ai[j] * pr[j];
      const double nr = pr[j] * sr[j] - pi[j] * si[j];
      pi[j] = pr[j] * si[j] + pi[j] * sr[j];
      pr[j] = nr;
    }
    *h = std::complex<double>(hr, hi);
  }
}

// Band average over the K subcarriers k = 0..K−1 of the carrier of
// |H(k)|² = |Σ_p a_p e^{−j2πkΔf τ_p}|²: Σ_p |a_p|² + 2·Re Σ_{p<q} a_p a_q* D(τ_p − τ_q)
// with D(Δ) = (1/K) Σ_k e^{−j2πkΔfΔ} = e^{−jπ(K−1)ΔfΔ}·sin(πKΔfΔ)/(K sin(πΔfΔ)).
double band_power(const std::vector<ChannelTap>& taps, const radio::Numerology& num) {
  const double k = static_cast<double>(num.n_subcarriers());
  const double x = M_PI * num.scs_hz();
  double p = 0.0;
  for (std::size_t a = 0; a < taps.size(); ++a) {
    p += std::norm(taps[a].a);
    for (std::size_t b = a + 1; b < taps.size(); ++b) {
      const double d = taps[a].tau_s - taps[b].tau_s;
      const double s = std::sin(x * d);
      const double mag = std::abs(s) < 1e-12 ? 1.0 : std::sin(k * x * d) / (k * s);
      const std::complex<double> dk(mag * std::cos(x * (k - 1.0) * d), -mag * std::sin(x * (k - 1.0) * d));
      p += 2.0 * std::real(taps[a].a * std::conj(taps[b].a) * dk);
    }
  }
  return p;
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

  // TR 38.901 world (docs/radio.md): its fields per cell, seeded apart from
  // the draws above so that the world off leaves every stream as it was.
  const LosStateConfig& ls = channel_.los_state;
  const radio::Environment env = channel_.environment;
  const double fc = radio_.numerology.carrier_hz;
  excess_ = nlos_excess_stats(channel_, fc);
  ds_los_ = radio::delay_spread_stats(env, true, fc);
  ds_nlos_ = radio::delay_spread_stats(env, false, fc);
  k_stats_ = radio::k_factor_stats(env);
  const bool tdl = channel_.multipath == MultipathModel::Tdl;
  if (tdl) {
    tdl_los_ = scaled_tdl(channel_.tdl.los_profile, 1.0, channel_.tdl.k_factor_db);
    tdl_nlos_ = scaled_tdl(channel_.tdl.nlos_profile, 1.0);
  }
  for (const radio::CellConfig& cell : cells_) {
    auto seed_of = [&](uint64_t tag) { return splitmix64(channel_.seed ^ (tag << 32) ^ cell.gnb_id); };
    if (ls.enabled) {
      const double d_co = ls.correlation_m > 0.0 ? ls.correlation_m : radio::los_state_correlation_m(env);
      los_field_.emplace_back(env, d_co, ls.sinusoids, seed_of(0x1051));
      excess_field_.emplace_back(1.0, excess_.correlation_m, ls.sinusoids, seed_of(0x1052));
      if (channel_.shadowing) {
        const radio::PathLossModel m = radio::nlos_path_loss_model(env);
        shadow_nlos_.emplace_back(radio::shadow_sigma_db(m, 500.0, cell.p_GinW.z(), 1.0, fc),
                                  radio::shadow_correlation_m(m), channel_.shadow_sinusoids, seed_of(0x1053));
      }
    }
    if (tdl && channel_.tdl.delay_spread_ns <= 0.0) {
      ds_los_field_.emplace_back(1.0, ds_los_.correlation_m, ls.sinusoids, seed_of(0x1054));
      ds_nlos_field_.emplace_back(1.0, ds_nlos_.correlation_m, ls.sinusoids, seed_of(0x1055));
    }
    if (tdl && channel_.tdl.k_factor_from_table)
      k_field_.emplace_back(k_stats_.sigma_db, k_stats_.correlation_m, ls.sinusoids, seed_of(0x1056));
  }
}

GnbEmulator::LinkState GnbEmulator::state_38901(std::size_t i, const Eigen::Vector3d& p_AinW, double d2d_m) const {
  LinkState st;
  if (!channel_.los_state.enabled) return st;
  if (channel_.los_state.stochastic && !los_field_[i].los(p_AinW.x(), p_AinW.y(), d2d_m)) {
    st.nlos = true;
    return st;
  }
  const double wavelength_m = radio::kSpeedOfLight_mps / radio_.numerology.carrier_hz;
  for (const Blocker& b : channel_.los_state.blockers) {
    if (!segment_hits_box(p_AinW, cells_[i].p_GinW, b)) continue;
    const bool inside = segment_hits_box(p_AinW, p_AinW, b);
    if (!channel_.los_state.blockers_diffract || inside) {
      st = LinkState{};
      st.nlos = true;
      return st;
    }
    const Diffraction d = knife_edge(p_AinW, cells_[i].p_GinW, b, wavelength_m);
    st.diffracted = true;
    st.loss_db += d.loss_db;  // several blockers: losses and excesses add
    st.excess_m += d.excess_m;
  }
  return st;
}

double GnbEmulator::excess_delay_s(std::size_t i, const Eigen::Vector3d& p_AinW) const {
  return std::pow(10.0, excess_.mu_lg + excess_.sigma_lg * excess_field_[i].at(p_AinW.x(), p_AinW.y()));
}

double GnbEmulator::delay_spread_s(std::size_t i, const Eigen::Vector3d& p_AinW, bool nlos) const {
  if (channel_.tdl.delay_spread_ns > 0.0) return 1e-9 * channel_.tdl.delay_spread_ns;
  const radio::LogNormalStats& st = nlos ? ds_nlos_ : ds_los_;
  const ShadowField& g = nlos ? ds_nlos_field_[i] : ds_los_field_[i];
  return std::pow(10.0, st.mu_lg + st.sigma_lg * g.at(p_AinW.x(), p_AinW.y()));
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
  Receiver ue;
  ue.rx_teg_s = rx_teg_s_;
  ue.clock = &ue_clock_;
  return observe_by(i, epoch_index, epoch_stamp_ns, p_AinW, ue);
}

void GnbEmulator::add_pru(uint32_t pru_id, const Eigen::Vector3d& p_true) {
  // Streams of its own (tags 0x9e0.. with its id): no draw of the UE's world moves.
  std::mt19937_64 rng(splitmix64(channel_.seed ^ (0x9e0ull << 32) ^ pru_id));
  std::normal_distribution<double> n01(0.0, 1.0);
  Pru p{pru_id, p_true, 1e-9 * channel_.pru.rx_teg_sigma_ns * n01(rng),
        UeClock(channel_.timing.ue_clock, splitmix64(channel_.seed ^ (0x9e1ull << 32) ^ pru_id))};
  pru_.emplace(std::move(p));
}

double GnbEmulator::pru_rx_teg_s() const {
  if (!pru_) throw std::logic_error("GnbEmulator: no PRU deployed");
  return pru_->rx_teg_s;
}

const UeClock& GnbEmulator::pru_clock() const {
  if (!pru_) throw std::logic_error("GnbEmulator: no PRU deployed");
  return pru_->clock;
}

std::vector<radio::PrsObservation> GnbEmulator::pru_epoch(int64_t epoch_index, int64_t epoch_stamp_ns) {
  if (!pru_) throw std::logic_error("GnbEmulator::pru_epoch: no PRU deployed");
  pru_->clock.advance(epoch_stamp_ns);
  Receiver rx;
  rx.rx_teg_s = pru_->rx_teg_s;
  rx.clock = &pru_->clock;
  rx.salt = splitmix64((0x9e2ull << 32) ^ pru_->id);
  rx.advances_sync = false;
  std::vector<radio::PrsObservation> out;
  out.reserve(cells_.size());
  for (std::size_t i = 0; i < cells_.size(); ++i)
    if (auto o = observe_by(i, epoch_index, epoch_stamp_ns, pru_->p_true, rx)) out.push_back(std::move(*o));
  return out;
}

std::optional<radio::PrsObservation> GnbEmulator::observe_by(std::size_t i, int64_t epoch_index, int64_t epoch_stamp_ns,
                                                             const Eigen::Vector3d& p_AinW, const Receiver& rx) {
  const radio::CellConfig& cell = cells_.at(i);
  const double t_s = 1e-9 * static_cast<double>(epoch_stamp_ns);
  for (const Outage& o : channel_.outages)
    if (t_s >= o.start_s && t_s < o.start_s + o.duration_s && applies(o.gnb_ids, cell.gnb_id)) return std::nullopt;

  const radio::Numerology& num = radio_.numerology;
  const uint64_t seed = splitmix64(channel_.seed ^ splitmix64(static_cast<uint64_t>(epoch_index)) ^
                                   (static_cast<uint64_t>(cell.gnb_id) << 40) ^ rx.salt);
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
  // TR 38.901 world: a link blocked (the barn) or NLoS by its LoS-state field
  // takes the environment's NLoS path loss and shadowing and a first-path
  // excess delay (docs/radio.md, "A TR 38.901 world").
  const bool zone_nlos = nlos;
  const LinkState state = state_38901(i, p_AinW, d2d_m);
  const bool nlos_w = state.nlos;
  double random_excess_s = 0.0;
  if (nlos_w) {
    nlos = true;
    random_excess_s = excess_delay_s(i, p_AinW);
    excess_s += random_excess_s;
  }
  if (state.diffracted) {  // the direct path is blocked: NLoS in the truth, LoS statistics
    nlos = true;
    excess_s += state.excess_m / radio::kSpeedOfLight_mps;
    extra_loss_db += state.loss_db;
  }
  const bool nlos_taps = zone_nlos || nlos_w;  // the taps' profile: a diffracted link keeps LoS's
  // The PRU hears the sync error the UE's observation of this slot set.
  if (!rx.advances_sync && sync_last_ns_[i] != obs.stamp_ns)
    throw std::logic_error("GnbEmulator: the PRU observes gNB " + std::to_string(cell.gnb_id) +
                           " at a slot the UE's epoch did not emulate first");
  const double sync_s = rx.advances_sync ? advance_sync(i, obs.stamp_ns, seed) : sync_error_s(i);
  // TEGs and the receiver's clock (zero unless configured; timing_errors.hpp).
  const double clock_s = channel_.timing.ue_clock.enabled() ? rx.clock->offset_s(obs.stamp_ns) : 0.0;
  const double teg_s = tx_teg_s_[i] + rx.rx_teg_s;
  const double tau1_s = range_m / radio::kSpeedOfLight_mps + sync_s + excess_s + (teg_s + clock_s);
  const double pl_db =
      radio::path_loss_db(nlos_w ? radio::nlos_path_loss_model(channel_.environment) : channel_.path_loss, d2d_m,
                          cell.p_GinW.z(), p_AinW.z(), num.carrier_hz, channel_.rma);
  const double sf_db = channel_.shadowing ? (nlos_w ? shadow_nlos_[i] : shadow_[i]).at(p_AinW.x(), p_AinW.y()) : 0.0;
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
  obs.truth.nlos_excess_s = random_excess_s;

  // Channel taps: the first path (LoS, or the first arrival in an NLoS zone)
  // with a random carrier phase, then Rayleigh taps; or (multipath.model:
  // tdl) the TDL profile of the link's state, powers summing to the link
  // budget's, delays τ_n·DS after the first path (TR 38.901 §7.7.2-3).
  std::vector<ChannelTap>& taps = taps_;
  taps.clear();
  double tap_power = 1.0;
  if (channel_.multipath == MultipathModel::Tdl) {
    const double ds_s = delay_spread_s(i, p_AinW, nlos_taps);
    const std::vector<TdlTap>* profile = nlos_taps ? &tdl_nlos_ : &tdl_los_;
    if (!nlos_taps && channel_.tdl.k_factor_from_table) {
      tdl_k_ = with_channel_k_factor(tdl_los_, k_stats_.mu_db + k_field_[i].at(p_AinW.x(), p_AinW.y()));
      profile = &tdl_k_;
    }
    for (const TdlTap& t : *profile) {
      std::complex<double> a;
      if (t.specular) {
        a = std::polar(std::sqrt(snr_re * t.power), uphase(rng));
      } else {
        const double re = n01(rng);
        const double im = n01(rng);
        a = std::sqrt(snr_re * t.power / 2.0) * std::complex<double>(re, im);
      }
      taps.push_back({a, tau1_s + ds_s * t.delay_s});
    }
  } else {
    taps.push_back({std::polar(std::sqrt(snr_re), uphase(rng)), tau1_s});
    for (const MultipathTap& t : channel_.taps) {
      const double p = radio::db_to_linear(t.power_db);
      tap_power += p;
      const std::complex<double> g(n01(rng), n01(rng));
      taps.push_back({std::sqrt(snr_re * p / 2.0) * g, tau1_s + 1e-9 * t.delay_ns});
    }
  }

  // CSI-RS RSSI: signal (all taps: their mean power, or with
  // rssi_fast_fading this epoch's faded realisation averaged over the
  // carrier) plus noise over the carrier, then the stated measurement noise.
  const double signal = channel_.rssi_fast_fading ? band_power(taps, num) / snr_re : tap_power;
  const double rx_mw = radio::db_to_linear(link.rx_power_dbm) * signal + radio::db_to_linear(link.noise_power_dbm);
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
  // M taps at a time (independent phasor chains; the per-tap recursion is
  // latency-bound), each H(k) summed in tap order as before.
  for (std::size_t t = 0; t < taps.size(); t += 4) {
    const std::size_t m = std::min<std::size_t>(4, taps.size() - t);
    if (m == 4) accumulate_taps<4>(&taps[t], dw, k_min, k_max, h_k.data());
    if (m == 3) accumulate_taps<3>(&taps[t], dw, k_min, k_max, h_k.data());
    if (m == 2) accumulate_taps<2>(&taps[t], dw, k_min, k_max, h_k.data());
    if (m == 1) accumulate_taps<1>(&taps[t], dw, k_min, k_max, h_k.data());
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
