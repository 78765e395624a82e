#include "nr5g/radio/prs.hpp"

#include <cmath>
#include <stdexcept>

#include "nr5g/radio/numerology.hpp"

namespace nr5g::radio {

std::vector<uint8_t> gold_sequence(uint32_t c_init, std::size_t length) {
  // Registers hold 31 bits, bit i = x(n + i). x1(0) = 1, x1(1..30) = 0; x2 = c_init.
  constexpr std::size_t kNc = 1600;
  uint32_t x1 = 1u;
  uint32_t x2 = c_init & 0x7fffffffu;
  auto step = [&]() {
    const uint32_t n1 = (x1 ^ (x1 >> 3)) & 1u;                          // x1(n+3)+x1(n)
    const uint32_t n2 = (x2 ^ (x2 >> 1) ^ (x2 >> 2) ^ (x2 >> 3)) & 1u;  // x2(n+3..n)
    x1 = (x1 >> 1) | (n1 << 30);
    x2 = (x2 >> 1) | (n2 << 30);
  };
  for (std::size_t n = 0; n < kNc; ++n) step();
  std::vector<uint8_t> c(length);
  for (std::size_t n = 0; n < length; ++n) {
    c[n] = static_cast<uint8_t>((x1 ^ x2) & 1u);
    step();
  }
  return c;
}

uint32_t prs_c_init(uint32_t n_id, uint32_t slot, uint32_t symbol) {
  if (n_id > 4095) throw std::invalid_argument("PRS n_ID must be 0..4095");
  const uint64_t hi = n_id / 1024u, lo = n_id % 1024u;
  const uint64_t v = (uint64_t{1} << 22) * hi +
                     (uint64_t{1} << 10) * (uint64_t{kSymbolsPerSlot} * slot + symbol + 1u) * (2u * lo + 1u) + lo;
  return static_cast<uint32_t>(v % (uint64_t{1} << 31));
}

std::vector<std::complex<float>> qpsk_sequence(uint32_t c_init, std::size_t count) {
  const std::vector<uint8_t> c = gold_sequence(c_init, 2 * count);
  const float a = static_cast<float>(1.0 / std::sqrt(2.0));
  std::vector<std::complex<float>> r(count);
  for (std::size_t m = 0; m < count; ++m) r[m] = {c[2 * m] ? -a : a, c[2 * m + 1] ? -a : a};
  return r;
}

bool is_valid_comb_symbols(int comb, int n_symbols) {
  switch (comb) {
    case 2:
      return n_symbols == 2 || n_symbols == 4 || n_symbols == 6 || n_symbols == 12;
    case 4:
      return n_symbols == 4 || n_symbols == 12;
    case 6:
      return n_symbols == 6 || n_symbols == 12;
    case 12:
      return n_symbols == 12;
    default:
      return false;
  }
}

void validate(const PrsResource& res) {
  const std::string kl = "(K=" + std::to_string(res.comb) + ", L=" + std::to_string(res.n_symbols) + ")";
  if (res.comb != 2 && res.comb != 4 && res.comb != 6 && res.comb != 12)
    throw std::invalid_argument("PRS comb size K=" + std::to_string(res.comb) +
                                " is not one of 2, 4, 6, 12 (TS 38.211 7.4.1.7.3)");
  if (!is_valid_comb_symbols(res.comb, res.n_symbols))
    throw std::invalid_argument("PRS " + kl +
                                " is not allowed: K=2 needs L in {2,4,6,12}, K=4 {4,12}, K=6 {6,12}, "
                                "K=12 {12} (TS 38.211 Table 7.4.1.7.3-1)");
  if (res.l_start < 0 || res.l_start + res.n_symbols > kSymbolsPerSlot)
    throw std::invalid_argument("PRS l_start=" + std::to_string(res.l_start) + " with L=" +
                                std::to_string(res.n_symbols) + " does not fit the 14-symbol slot (l_start + L <= 14)");
  if (res.k_offset < 0 || res.k_offset >= res.comb)
    throw std::invalid_argument("PRS k_offset=" + std::to_string(res.k_offset) +
                                " must be 0..K-1 for K=" + std::to_string(res.comb));
  if (res.n_prb < 24 || res.n_prb > 272 || res.n_prb % 4 != 0)
    throw std::invalid_argument("PRS bandwidth " + std::to_string(res.n_prb) + " PRBs: must be 24...272 in steps of 4");
}

int k_prime(int comb, int symbol_in_resource) {
  // TS 38.211 Table 7.4.1.7.3-1 (the pattern repeats with period K).
  static constexpr int k2[2] = {0, 1};
  static constexpr int k4[4] = {0, 2, 1, 3};
  static constexpr int k6[6] = {0, 3, 1, 4, 2, 5};
  static constexpr int k12[12] = {0, 6, 3, 9, 1, 7, 4, 10, 2, 8, 5, 11};
  const int i = symbol_in_resource % comb;
  switch (comb) {
    case 2:
      return k2[i];
    case 4:
      return k4[i];
    case 6:
      return k6[i];
    case 12:
      return k12[i];
    default:
      throw std::invalid_argument("PRS comb size must be 2, 4, 6 or 12");
  }
}

std::vector<PrsRe> prs_resource_elements(const PrsResource& res, uint32_t n_id, uint32_t slot) {
  validate(res);
  const int per_symbol = kSubcarriersPerPrb * res.n_prb / res.comb;
  std::vector<PrsRe> out;
  out.reserve(prs_re_count(res));
  for (int i = 0; i < res.n_symbols; ++i) {
    const int l = res.l_start + i;
    const auto r =
        qpsk_sequence(prs_c_init(n_id, slot, static_cast<uint32_t>(l)), static_cast<std::size_t>(per_symbol));
    const int shift = (res.k_offset + k_prime(res.comb, i)) % res.comb;
    for (int m = 0; m < per_symbol; ++m) out.push_back({m * res.comb + shift, l, r[static_cast<std::size_t>(m)]});
  }
  return out;
}

}  // namespace nr5g::radio
