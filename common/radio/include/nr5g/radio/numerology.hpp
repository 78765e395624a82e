// NR numerology (TS 38.211 §4.2-4.3): subcarrier spacing, FFT size, sample
// rate, PRBs. Only normal cyclic prefix (14 symbols per slot) is modelled.
#pragma once

#include <cstdint>
#include <string>

namespace nr5g::radio {

inline constexpr double kSpeedOfLight_mps = 299792458.0;
inline constexpr int kSubcarriersPerPrb = 12;
inline constexpr int kSymbolsPerSlot = 14;  // normal CP

struct Numerology {
  int scs_khz = 60;  // subcarrier spacing Δf = 15·2^mu kHz
  int mu = 2;        // numerology index
  int n_fft = 2048;  // FFT size of the OFDM (de)modulator
  int n_prb = 132;   // PRBs of the PRS allocation
  double carrier_hz = 3.5e9;

  double scs_hz() const { return 1e3 * scs_khz; }
  double sample_rate_hz() const { return n_fft * scs_hz(); }
  /// Range of one whole time-domain sample: c / (N_fft·Δf).
  double range_per_sample_m() const { return kSpeedOfLight_mps / sample_rate_hz(); }
  int n_subcarriers() const { return kSubcarriersPerPrb * n_prb; }
  double bandwidth_hz() const { return n_subcarriers() * scs_hz(); }
  int slots_per_frame() const { return 10 << mu; }
  double slot_s() const { return 1e-3 / (1 << mu); }
  /// Useful symbol duration T_u = 1/Δf: the delay ambiguity of the PRS.
  double symbol_s() const { return 1.0 / scs_hz(); }
};

/// Builds and validates a numerology. PRS is defined for 15/30/60/120 kHz
/// only (TS 38.211 §7.4.1.7); `allow_nonstandard_prs` also admits 240 kHz
/// (the paper's FR2 setting). Throws std::invalid_argument naming the problem.
Numerology make_numerology(int scs_khz, int n_fft, int n_prb, double carrier_hz, bool allow_nonstandard_prs = false);

}  // namespace nr5g::radio
