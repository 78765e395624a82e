// Positioning reference signal (TS 38.211 §7.4.1.7): the length-31 Gold
// sequence of §5.2.1, its QPSK symbols, c_init of §7.4.1.7.2 and the comb
// resource-element mapping of §7.4.1.7.3 (comb K, k′ table, l_start, L).
#pragma once

#include <complex>
#include <cstdint>
#include <string>
#include <vector>

namespace nr5g::radio {

/// c(n), n = 0..length-1, of the pseudo-random sequence of TS 38.211 §5.2.1
/// (Nc = 1600, x1 fixed, x2 seeded with c_init). One value 0/1 per byte.
std::vector<uint8_t> gold_sequence(uint32_t c_init, std::size_t length);

/// c_init of the PRS in symbol l of slot n_s,f (TS 38.211 §7.4.1.7.2), n_ID in 0..4095.
uint32_t prs_c_init(uint32_t n_id, uint32_t slot, uint32_t symbol);

/// r(m) = (1-2c(2m))/√2 + j(1-2c(2m+1))/√2, m = 0..count-1.
std::vector<std::complex<float>> qpsk_sequence(uint32_t c_init, std::size_t count);

/// One PRS resource (the frequency/time pattern; n_ID is per cell).
struct PrsResource {
  int comb = 6;       // K_comb ∈ {2, 4, 6, 12}
  int n_symbols = 6;  // L
  int l_start = 0;    // first OFDM symbol in the slot
  int k_offset = 0;   // RE offset, 0..K-1
  int n_prb = 132;    // PRS bandwidth in PRBs (24..272, step 4)
};

/// Throws std::invalid_argument naming the problem when (K, L, l_start,
/// k_offset, PRBs) is not allowed: valid (K, L) are K=2: L∈{2,4,6,12};
/// K=4: {4,12}; K=6: {6,12}; K=12: {12}; l_start + L ≤ 14.
void validate(const PrsResource& res);
/// True when (K, L) is in the table above.
bool is_valid_comb_symbols(int comb, int n_symbols);

/// k′ of TS 38.211 Table 7.4.1.7.3-1 for the (l − l_start)-th PRS symbol.
int k_prime(int comb, int symbol_in_resource);

/// One PRS resource element: subcarrier k (0 = lowest subcarrier of the PRS
/// allocation), OFDM symbol l in the slot, and its QPSK value r.
struct PrsRe {
  int k;
  int l;
  std::complex<float> r;
};

/// The REs of one resource in the slot, in the documented order used on the
/// wire: symbol-major (l = l_start … l_start+L−1), then m = 0 … 12·N_PRB/K − 1
/// (ascending k). k = m·K + ((k_offset + k′) mod K); r = r_l(m) with c_init(n_ID, slot, l).
std::vector<PrsRe> prs_resource_elements(const PrsResource& res, uint32_t n_id, uint32_t slot);

/// Number of REs of the resource (12·N_PRB/K per symbol, times L).
inline std::size_t prs_re_count(const PrsResource& res) {
  return static_cast<std::size_t>(12 * res.n_prb / res.comb) * static_cast<std::size_t>(res.n_symbols);
}

}  // namespace nr5g::radio
