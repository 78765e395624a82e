#include "nr5g/ue_receiver/toa_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <unsupported/Eigen/FFT>

#include "nr5g/radio/bounds.hpp"

namespace nr5g::ue_receiver {
namespace {

int next_pow2(int n) {
  int p = 1;
  while (p < n) p <<= 1;
  return p;
}

Eigen::FFT<double>& fft_engine() {
  // kissfft plans are cached per size inside the object; one per thread.
  thread_local Eigen::FFT<double> fft = [] {
    Eigen::FFT<double> f;
    f.SetFlag(Eigen::FFT<double>::Unscaled);
    return f;
  }();
  return fft;
}

}  // namespace

ToaEstimator::ToaEstimator(const radio::RadioConfig& radio, ToaEstimatorConfig cfg)
    : num_(radio.numerology), cfg_(cfg) {
  if (cfg_.oversample < 1 || cfg_.oversample > 64) throw std::invalid_argument("ToA oversample must be 1..64");
  n_sc_ = radio::kSubcarriersPerPrb * radio.prs.n_prb;
  beta_hz_ = radio::rms_bandwidth_hz(radio.prs, num_);
  const int n = cfg_.method == ToaMethod::WholeSamplePeak ? num_.n_fft : cfg_.oversample * next_pow2(n_sc_);
  h_.assign(static_cast<std::size_t>(n_sc_), {});
  count_.assign(static_cast<std::size_t>(n_sc_), 0);
  x_.assign(static_cast<std::size_t>(n), {});
  tmp_.assign(static_cast<std::size_t>(n), {});
  p_.assign(static_cast<std::size_t>(n), 0.0);
  scratch_.assign(static_cast<std::size_t>(n), 0.0);
}

ToaEstimate ToaEstimator::estimate(const std::vector<std::complex<float>>& res,
                                   const std::vector<radio::PrsRe>& reference, double expected_toa_s) {
  ToaEstimate out;
  if (res.size() != reference.size() || res.empty()) return out;
  const double scs = num_.scs_hz();
  const double t_u = 1.0 / scs;

  // 1. LS channel estimate per subcarrier (|r| = 1), averaging repeats (L > K).
  std::fill(h_.begin(), h_.end(), std::complex<double>{});
  std::fill(count_.begin(), count_.end(), 0);
  for (std::size_t i = 0; i < res.size(); ++i) {
    const auto k = static_cast<std::size_t>(reference[i].k);
    if (k >= h_.size()) return out;
    const std::complex<double> y(res[i].real(), res[i].imag());
    const std::complex<double> r(reference[i].r.real(), reference[i].r.imag());
    h_[k] += y * std::conj(r);
    ++count_[k];
  }
  for (std::size_t k = 0; k < h_.size(); ++k)
    if (count_[k] > 1) h_[k] /= static_cast<double>(count_[k]);

  // 2. Zero-padded IFFT: x[n] = Σ_k H_k e^{j2πkn/N} samples g(τ) at τ = n/(N·Δf).
  const std::size_t n = x_.size();
  delay_profile(h_, p_);
  const double bin_s = 1.0 / (static_cast<double>(n) * scs);
  // Search window around the expected delay (the receiver's timing
  // assistance); everywhere when none is given.
  std::size_t w_lo = 0, w_len = n;
  if (std::isfinite(expected_toa_s) && cfg_.search_window_ns > 0.0) {
    const double half = std::min(0.5 * static_cast<double>(n), cfg_.search_window_ns * 1e-9 / bin_s);
    double centre = std::fmod(expected_toa_s / bin_s, static_cast<double>(n));
    if (centre < 0.0) centre += static_cast<double>(n);
    w_lo = static_cast<std::size_t>(std::fmod(centre - half + static_cast<double>(n), static_cast<double>(n)));
    w_len = std::min(n, static_cast<std::size_t>(2.0 * half) + 1);
  }
  std::size_t n_max = w_lo;
  for (std::size_t j = 0; j < w_len; ++j) {
    const std::size_t i = (w_lo + j) % n;
    if (p_[i] > p_[n_max]) n_max = i;
  }
  // Noise floor: the median of an exponential variable is ln2 times its mean;
  // the channel occupies few bins, so the median is the noise's.
  std::copy(p_.begin(), p_.end(), scratch_.begin());
  std::nth_element(scratch_.begin(), scratch_.begin() + static_cast<std::ptrdiff_t>(n / 2), scratch_.end());
  const double noise_mean = std::max(scratch_[n / 2] / std::log(2.0), 1e-300);

  double tau_s = 0.0, peak = 0.0;
  double noise_snr = noise_mean;  // refined below for the sub-sample method
  if (cfg_.method == ToaMethod::WholeSamplePeak) {
    tau_s = static_cast<double>(n_max) * bin_s;
    peak = p_[n_max];
  } else {
    // 3. Strongest path: refine, then cancel it from the channel estimate.
    std::complex<double> g;
    tau_s = refine(h_, p_, n_max, peak, g);
    const Path strongest_path{tau_s, g};
    Path first_path = strongest_path;
    bool two_paths = false;
    const double c = 0.5 * static_cast<double>(n_sc_ - 1);
    const std::complex<double> a = g / static_cast<double>(n_sc_);
    h_res_.resize(h_.size());
    {
      const std::complex<double> w = std::polar(1.0, -2.0 * M_PI * scs * tau_s);
      std::complex<double> z = std::polar(1.0, 2.0 * M_PI * c * scs * tau_s);
      for (std::size_t k = 0; k < h_.size(); ++k) {
        h_res_[k] = h_[k] - a * z;
        z *= w;
      }
    }
    // The residual's delay profile is needed only in the search-back window,
    // so it is evaluated there in closed form instead of by a second IFFT:
    // IFFT(h - a z)[i] = x[i] - a e^{j2π c Δf τ} S(i/N - Δf τ), with x the
    // first IFFT and S(θ) = Σ_k e^{j2πkθ} = e^{jπ(K-1)θ} sin(πKθ) / sin(πθ)
    // (K at θ = 0).
    const double thr = std::max(peak * std::pow(10.0, -0.1 * cfg_.first_path_rel_db),
                                noise_mean * std::pow(10.0, 0.1 * cfg_.first_path_snr_db));
    const double strongest_bin = tau_s / bin_s;
    const double guard = 0.75 / (static_cast<double>(n_sc_) * scs) / bin_s;
    const double back = std::min(0.5 * static_cast<double>(n), cfg_.search_back_ns * 1e-9 / bin_s);
    {
      const auto ni = static_cast<int64_t>(n);
      const double k_sc = static_cast<double>(n_sc_);
      const std::complex<double> a_rot = a * std::polar(1.0, 2.0 * M_PI * c * scs * tau_s);
      const auto first = static_cast<int64_t>(std::floor(strongest_bin - std::ceil(back))) - 2;
      const auto last = static_cast<int64_t>(std::ceil(strongest_bin - guard)) + 2;
      for (int64_t b = first; b <= last; ++b) {
        const auto i = static_cast<std::size_t>(((b % ni) + ni) % ni);
        const double theta = static_cast<double>(i) / static_cast<double>(n) - scs * tau_s;
        const double den = std::sin(M_PI * theta);
        const std::complex<double> sum =
            std::abs(den) < 1e-12 ? std::complex<double>(k_sc, 0.0)
                                  : std::polar(std::sin(M_PI * k_sc * theta) / den, M_PI * (k_sc - 1.0) * theta);
        scratch_[i] = std::norm(tmp_[i] - a_rot * sum);
      }
    }
    // 4. Earliest residual peak before it, above both thresholds, outside
    // the strongest path's resolution cell.
    for (double j = std::ceil(back); j > guard; j -= 1.0) {
      const auto i = static_cast<std::size_t>(
          std::fmod(std::round(strongest_bin - j) + 2.0 * static_cast<double>(n), static_cast<double>(n)));
      const double pm = scratch_[(i + n - 1) % n], pp = scratch_[(i + 1) % n];
      if (scratch_[i] >= thr && scratch_[i] >= pm && scratch_[i] >= pp) {
        double peak_first = 0.0;
        std::complex<double> g_first;
        tau_s = refine(h_res_, scratch_, i, peak_first, g_first);
        peak = peak_first;
        first_path = {tau_s, g_first};
        two_paths = true;
        // The first path leaves the residual too (for the noise below).
        const std::complex<double> a1 = g_first / static_cast<double>(n_sc_);
        const std::complex<double> w1 = std::polar(1.0, -2.0 * M_PI * scs * tau_s);
        std::complex<double> z1 = std::polar(1.0, 2.0 * M_PI * c * scs * tau_s);
        for (std::size_t k = 0; k < h_res_.size(); ++k) {
          h_res_[k] -= a1 * z1;
          z1 *= w1;
        }
        break;
      }
    }
    // 5. The noise the SNR (so the reported CRLB) is taken against: the
    // residual channel per subcarrier, once the fitted path(s) are removed.
    // The median floor above stays the detection threshold's; at high SNR it
    // measures the strongest path's sidelobes, not the noise (paper FR1, 74 dB:
    // 14 dB too high, every range σ 5x its CRLB; docs/radio.md). E|r_k|^2 is
    // the per-RE noise over count_k, and a delay-profile bin sums those
    // variances, so the bin's noise is Σ|r_k|^2 over the used subcarriers
    // (paths left in the residual make it larger: a conservative σ).
    double resid = 0.0;
    for (std::size_t k = 0; k < h_res_.size(); ++k)
      if (count_[k] > 0) resid += std::norm(h_res_[k]);
    if (resid > 0.0) noise_snr = resid;
    out.evidence = evidence(strongest_path, first_path, two_paths, noise_mean);
  }

  tau_s = std::fmod(tau_s, t_u);
  if (tau_s < 0.0) tau_s += t_u;
  if (std::isfinite(expected_toa_s)) tau_s += std::round((expected_toa_s - tau_s) / t_u) * t_u;

  const double snr = peak / noise_snr;
  out.snr_out_db = 10.0 * std::log10(std::max(snr, 1e-30));
  out.range_crlb_m = radio::range_crlb_m(beta_hz_, snr);
  double sigma = out.range_crlb_m;
  if (cfg_.method == ToaMethod::WholeSamplePeak) {
    const double q = radio::kSpeedOfLight_mps * sample_period_s();
    sigma = std::sqrt(sigma * sigma + q * q / 12.0);
  }
  out.range_sigma_m = std::max(sigma, cfg_.range_sigma_floor_m);
  out.toa_s = tau_s;
  out.ok = std::isfinite(tau_s) && out.snr_out_db >= cfg_.min_snr_db;
  return out;
}

void ToaEstimator::delay_profile(const std::vector<std::complex<double>>& h, std::vector<double>& p) {
  std::fill(x_.begin(), x_.end(), std::complex<double>{});
  std::copy(h.begin(), h.end(), x_.begin());
  fft_engine().inv(tmp_.data(), x_.data(), static_cast<Eigen::Index>(x_.size()));
  for (std::size_t i = 0; i < x_.size(); ++i) p[i] = std::norm(tmp_[i]);
}

NlosEvidence ToaEstimator::evidence(const Path& strongest, const Path& first, bool two_paths,
                                    double noise_floor) const {
  // The delay profile once the fitted path(s) are taken out, in closed form
  // as in step 4: r[b] = x[b] - Σ_p a_p e^{j2π c Δf τ_p} S(θ_p(b)), θ_p(b) =
  // (b - τ_p/bin)/N, S(θ) = e^{jπ(K-1)θ} sin(πKθ)/sin(πθ). S comes from two
  // phasors per path, u = e^{jπθ} and v = e^{jπKθ} (S = v u* Im v / Im u),
  // stepped bin by bin and re-anchored every 32 bins: no trigonometry in
  // the loop. The paths go into the power-delay profile as impulses of
  // energy |g|^2 N/K (Parseval: a path's bins sum to its peak times the
  // bins per resolution cell); the residual's bins count where they are
  // above both thresholds.
  NlosEvidence ev;
  const std::size_t n = x_.size();
  const double nd = static_cast<double>(n);
  const double k_sc = static_cast<double>(n_sc_);
  const double scs = num_.scs_hz();
  const double bin_s = 1.0 / (nd * scs);
  const double c = 0.5 * (k_sc - 1.0);
  const double p_s = std::norm(strongest.g), p_f = std::norm(first.g);
  if (!(p_s > 0.0)) return ev;
  ev.first_path_rel_db = two_paths ? std::min(0.0, 10.0 * std::log10(std::max(p_f / p_s, 1e-30))) : 0.0;
  ev.strongest_delay_s = two_paths ? std::max(0.0, strongest.tau_s - first.tau_s) : 0.0;

  struct Cancel {
    double bin = 0.0;           // τ_p in bins
    std::complex<double> a;     // a_p e^{j2π c Δf τ_p}
    std::complex<double> u, v;  // e^{jπθ}, e^{jπKθ} at the current bin
  };
  Cancel paths[2];
  const int n_paths = two_paths ? 2 : 1;
  const Path* fitted[2] = {&strongest, &first};
  for (int q = 0; q < n_paths; ++q) {
    paths[q].bin = fitted[q]->tau_s / bin_s;
    paths[q].a = fitted[q]->g / k_sc * std::polar(1.0, 2.0 * M_PI * c * scs * fitted[q]->tau_s);
  }
  const std::complex<double> du = std::polar(1.0, M_PI / nd), dv = std::polar(1.0, M_PI * k_sc / nd);
  const double thr = std::max(noise_floor * std::pow(10.0, 0.1 * cfg_.first_path_snr_db),
                              p_s * std::pow(10.0, -0.1 * cfg_.evidence_dynamic_range_db));
  const double sb = strongest.tau_s / bin_s;
  const auto b_lo = static_cast<int64_t>(std::floor(sb - std::min(0.5 * nd, cfg_.search_back_ns * 1e-9 / bin_s)));
  const auto b_hi = static_cast<int64_t>(std::ceil(sb + std::min(0.5 * nd, cfg_.evidence_window_ns * 1e-9 / bin_s)));
  const auto ni = static_cast<int64_t>(n);
  // Delays relative to the strongest path (small numbers in the sums).
  const double cells = nd / k_sc;
  double w = p_s * cells, wt = 0.0, wt2 = 0.0;
  if (two_paths) {
    const double d = first.tau_s - strongest.tau_s;
    w += p_f * cells;
    wt += p_f * cells * d;
    wt2 += p_f * cells * d * d;
  }
  double m1 = 0.0, m2 = 0.0, m3 = 0.0, m4 = 0.0;
  for (int64_t b = b_lo; b <= b_hi; ++b) {
    const auto i = static_cast<std::size_t>(((b % ni) + ni) % ni);
    std::complex<double> r = tmp_[i];
    for (int q = 0; q < n_paths; ++q) {
      Cancel& p = paths[q];
      const double theta = (static_cast<double>(b) - p.bin) / nd;
      if ((b - b_lo) % 32 == 0) {
        p.u = std::polar(1.0, M_PI * theta);
        p.v = std::polar(1.0, M_PI * k_sc * theta);
      } else {
        p.u *= du;
        p.v *= dv;
      }
      const double su = p.u.imag();
      const std::complex<double> s = std::abs(su) < 1e-7 ? k_sc * std::polar(1.0, M_PI * (k_sc - 1.0) * theta)
                                                         : p.v * std::conj(p.u) * (p.v.imag() / su);
      r -= p.a * s;
    }
    const double m = std::abs(tmp_[i]);
    const double m_sq = m * m;
    m1 += m;
    m2 += m_sq;
    m3 += m_sq * m;
    m4 += m_sq * m_sq;
    const double pr = std::norm(r);
    if (pr >= thr) {
      const double d = (static_cast<double>(b) - sb) * bin_s;
      w += pr;
      wt += pr * d;
      wt2 += pr * d * d;
    }
  }
  const double mean_d = wt / w;
  ev.rms_delay_spread_s = std::sqrt(std::max(0.0, wt2 / w - mean_d * mean_d));
  // Kurtosis of the magnitude, E[(m - μ)^4] / E[(m - μ)^2]^2, from raw moments.
  const double cnt = static_cast<double>(b_hi - b_lo + 1);
  const double mu = m1 / cnt, e2 = m2 / cnt, e3 = m3 / cnt, e4 = m4 / cnt;
  const double var = e2 - mu * mu;
  const double c4 = e4 - 4.0 * mu * e3 + 6.0 * mu * mu * e2 - 3.0 * mu * mu * mu * mu;
  ev.kurtosis = var > 0.0 ? c4 / (var * var) : 0.0;
  return ev;
}

double ToaEstimator::refine(const std::vector<std::complex<double>>& h, const std::vector<double>& p, std::size_t bin,
                            double& peak, std::complex<double>& g) const {
  const std::size_t n = p.size();
  const double scs = num_.scs_hz();
  const double bin_s = 1.0 / (static_cast<double>(n) * scs);
  // Parabolic start on the padded profile, then Newton on J(τ) = |g(τ)|²,
  // g(τ) = Σ_k H_k e^{j2π f_k τ} with f_k centred on the allocation.
  const double pm = p[(bin + n - 1) % n], p0 = p[bin], pp = p[(bin + 1) % n];
  const double den = pm - 2.0 * p0 + pp;
  const double frac = den < 0.0 ? std::clamp(0.5 * (pm - pp) / den, -0.5, 0.5) : 0.0;
  double tau_s = (static_cast<double>(bin) + frac) * bin_s;
  const double c = 0.5 * static_cast<double>(n_sc_ - 1);
  for (int it = 0; it <= cfg_.refine_iterations; ++it) {
    const std::complex<double> w = std::polar(1.0, 2.0 * M_PI * scs * tau_s);
    std::complex<double> z = std::polar(1.0, -2.0 * M_PI * c * scs * tau_s);
    std::complex<double> g0{}, g1{}, g2{};
    for (int k = 0; k < n_sc_; ++k) {
      const double wk = 2.0 * M_PI * (static_cast<double>(k) - c) * scs;
      const std::complex<double> he = h[static_cast<std::size_t>(k)] * z;
      g0 += he;
      g1 += wk * he;
      g2 += wk * wk * he;
      z *= w;
    }
    g = g0;
    peak = std::norm(g0);
    if (it == cfg_.refine_iterations) break;
    // g' = j·g1, g'' = −g2: J' = 2Re(g0* j g1), J'' = 2(|g1|² − Re(g0* g2)).
    const double d1 = 2.0 * std::real(std::conj(g0) * std::complex<double>(0.0, 1.0) * g1);
    const double d2 = 2.0 * (std::norm(g1) - std::real(std::conj(g0) * g2));
    if (!(d2 < 0.0)) break;
    const double step = std::clamp(-d1 / d2, -bin_s, bin_s);
    tau_s += step;
    if (std::abs(step) < 1e-15) it = std::max(it, cfg_.refine_iterations - 1);  // one more pass refreshes g
  }
  return tau_s;
}

}  // namespace nr5g::ue_receiver
