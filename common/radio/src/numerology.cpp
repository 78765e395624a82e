#include "nr5g/radio/numerology.hpp"

#include <stdexcept>

namespace nr5g::radio {

Numerology make_numerology(int scs_khz, int n_fft, int n_prb, double carrier_hz, bool allow_nonstandard_prs) {
  Numerology n;
  int mu = -1;
  for (int m = 0; m <= 4; ++m)
    if ((15 << m) == scs_khz) mu = m;
  if (mu < 0)
    throw std::invalid_argument("subcarrier spacing " + std::to_string(scs_khz) +
                                " kHz is not an NR numerology (15, 30, 60, 120, 240 kHz)");
  if (mu == 4 && !allow_nonstandard_prs)
    throw std::invalid_argument(
        "PRS is defined for 15/30/60/120 kHz only (TS 38.211 7.4.1.7); 240 kHz needs "
        "allow_nonstandard_prs (the paper's FR2 setting)");
  if (n_fft < 128 || (n_fft & (n_fft - 1)) != 0)
    throw std::invalid_argument("FFT size " + std::to_string(n_fft) + " must be a power of two >= 128");
  if (n_prb < 24 || n_prb > 272 || n_prb % 4 != 0)
    throw std::invalid_argument("PRS bandwidth " + std::to_string(n_prb) +
                                " PRBs: must be 24...272 in steps of 4 (TS 38.211 7.4.1.7)");
  if (kSubcarriersPerPrb * n_prb > n_fft)
    throw std::invalid_argument(std::to_string(n_prb) + " PRBs (" + std::to_string(kSubcarriersPerPrb * n_prb) +
                                " subcarriers) do not fit an FFT of " + std::to_string(n_fft));
  if (!(carrier_hz > 4e8 && carrier_hz < 1.0e11))
    throw std::invalid_argument("carrier frequency must be within 0.4...100 GHz");
  n.scs_khz = scs_khz;
  n.mu = mu;
  n.n_fft = n_fft;
  n.n_prb = n_prb;
  n.carrier_hz = carrier_hz;
  return n;
}

}  // namespace nr5g::radio
