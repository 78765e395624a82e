#include "nr5g/gnb_emulator/tdl.hpp"

#include <cmath>
#include <stdexcept>

namespace nr5g::gnb_emulator {
namespace {

struct Row {
  double delay;     // normalised delay
  double power_db;  // dB
  bool specular;
};

// TR 38.901 Table 7.7.2-1: TDL-A (NLoS), 23 taps.
const std::vector<Row> kTdlA = {
    {0.0000, -13.4, false}, {0.3819, 0.0, false},   {0.4025, -2.2, false},  {0.5868, -4.0, false},
    {0.4610, -6.0, false},  {0.5375, -8.2, false},  {0.6708, -9.9, false},  {0.5750, -10.5, false},
    {0.7618, -7.5, false},  {1.5375, -15.9, false}, {1.8978, -6.6, false},  {2.2242, -16.7, false},
    {2.1718, -12.4, false}, {2.4942, -15.2, false}, {2.5119, -10.8, false}, {3.0582, -11.3, false},
    {4.0810, -12.7, false}, {4.4579, -16.2, false}, {4.5695, -18.3, false}, {4.7966, -18.9, false},
    {5.0066, -16.6, false}, {5.3043, -19.9, false}, {9.6586, -29.7, false}};
// Table 7.7.2-2: TDL-B (NLoS), 23 taps.
const std::vector<Row> kTdlB = {
    {0.0000, 0.0, false},   {0.1072, -2.2, false},  {0.2155, -4.0, false}, {0.2095, -3.2, false},
    {0.2870, -9.8, false},  {0.2986, -1.2, false},  {0.3752, -3.4, false}, {0.5055, -5.2, false},
    {0.3681, -7.6, false},  {0.3697, -3.0, false},  {0.5700, -8.9, false}, {0.5283, -9.0, false},
    {1.1021, -4.8, false},  {1.2756, -5.7, false},  {1.5474, -7.5, false}, {1.7842, -1.9, false},
    {2.0169, -7.6, false},  {2.8294, -12.2, false}, {3.0219, -9.8, false}, {3.6187, -11.4, false},
    {4.1067, -14.9, false}, {4.2790, -9.2, false},  {4.7834, -11.3, false}};
// Table 7.7.2-3: TDL-C (NLoS), 24 taps.
const std::vector<Row> kTdlC = {
    {0.0000, -4.4, false},  {0.2099, -1.2, false},  {0.2219, -3.5, false},  {0.2329, -5.2, false},
    {0.2176, -2.5, false},  {0.6366, 0.0, false},   {0.6448, -2.2, false},  {0.6560, -3.9, false},
    {0.6584, -7.4, false},  {0.7935, -7.1, false},  {0.8213, -10.7, false}, {0.9336, -11.1, false},
    {1.2285, -5.1, false},  {1.3083, -6.8, false},  {2.1704, -8.7, false},  {2.7105, -13.2, false},
    {4.2589, -13.9, false}, {4.6003, -13.9, false}, {5.4902, -15.8, false}, {5.6077, -17.1, false},
    {6.3065, -16.0, false}, {6.6374, -15.7, false}, {7.0427, -21.6, false}, {8.6523, -22.8, false}};
// Table 7.7.2-4: TDL-D (LoS, K1 = 13.3 dB), the specular tap and 13 Rayleigh taps.
const std::vector<Row> kTdlD = {
    {0.0, -0.2, true},     {0.0, -13.5, false},   {0.035, -18.8, false}, {0.612, -21.0, false}, {1.363, -22.8, false},
    {1.405, -17.9, false}, {1.804, -20.1, false}, {2.596, -21.9, false}, {1.775, -22.9, false}, {4.042, -27.8, false},
    {7.937, -23.6, false}, {9.424, -24.8, false}, {9.708, -30.0, false}, {12.525, -27.7, false}};
// Table 7.7.2-5: TDL-E (LoS, K1 = 22 dB), the specular tap and 14 Rayleigh taps.
const std::vector<Row> kTdlE = {{0.0, -0.03, true},     {0.0, -22.03, false},    {0.5133, -15.8, false},
                                {0.5440, -18.1, false}, {0.5630, -19.8, false},  {0.5440, -22.9, false},
                                {0.7112, -22.4, false}, {1.9092, -18.6, false},  {1.9293, -20.8, false},
                                {1.9589, -22.6, false}, {2.6426, -22.3, false},  {3.7136, -25.6, false},
                                {5.4524, -20.2, false}, {12.0034, -29.8, false}, {20.6519, -29.2, false}};

const std::vector<Row>& rows(TdlProfile p) {
  switch (p) {
    case TdlProfile::A:
      return kTdlA;
    case TdlProfile::B:
      return kTdlB;
    case TdlProfile::C:
      return kTdlC;
    case TdlProfile::D:
      return kTdlD;
    case TdlProfile::E:
      return kTdlE;
  }
  return kTdlA;
}

}  // namespace

TdlProfile tdl_profile_from_string(const std::string& name) {
  if (name == "tdl_a") return TdlProfile::A;
  if (name == "tdl_b") return TdlProfile::B;
  if (name == "tdl_c") return TdlProfile::C;
  if (name == "tdl_d") return TdlProfile::D;
  if (name == "tdl_e") return TdlProfile::E;
  throw std::invalid_argument("unknown TDL profile '" + name + "' (tdl_a ... tdl_e)");
}

const char* to_string(TdlProfile p) {
  switch (p) {
    case TdlProfile::A:
      return "tdl_a";
    case TdlProfile::B:
      return "tdl_b";
    case TdlProfile::C:
      return "tdl_c";
    case TdlProfile::D:
      return "tdl_d";
    case TdlProfile::E:
      return "tdl_e";
  }
  return "?";
}

bool tdl_has_los(TdlProfile p) { return p == TdlProfile::D || p == TdlProfile::E; }

double tdl_k_factor_db(TdlProfile p) {
  if (p == TdlProfile::D) return 13.3;
  if (p == TdlProfile::E) return 22.0;
  return -1e9;
}

double rms_delay_spread_s(const std::vector<double>& delays_s, const std::vector<double>& powers) {
  double p = 0.0, m1 = 0.0, m2 = 0.0;
  for (std::size_t i = 0; i < delays_s.size(); ++i) {
    p += powers[i];
    m1 += powers[i] * delays_s[i];
    m2 += powers[i] * delays_s[i] * delays_s[i];
  }
  if (p <= 0.0) return 0.0;
  m1 /= p;
  return std::sqrt(std::max(0.0, m2 / p - m1 * m1));
}

std::vector<TdlTap> with_channel_k_factor(const std::vector<TdlTap>& taps, double k_db) {
  std::vector<double> d, w;
  double rayleigh = 0.0;
  for (const TdlTap& t : taps) {
    d.push_back(t.delay_s);
    w.push_back(t.power);
    if (!t.specular) rayleigh += t.power;
  }
  const double ds = rms_delay_spread_s(d, w);
  const double k = std::pow(10.0, k_db / 10.0);
  std::vector<TdlTap> out = taps;
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i].power = out[i].specular ? k / (1.0 + k) : taps[i].power / rayleigh / (1.0 + k);
    w[i] = out[i].power;
  }
  const double scale = ds / rms_delay_spread_s(d, w);
  for (TdlTap& t : out) t.delay_s *= scale;
  return out;
}

std::vector<TdlTap> scaled_tdl(TdlProfile p, double ds_s, double k_factor_db) {
  const std::vector<Row>& r = rows(p);
  std::vector<TdlTap> taps;
  taps.reserve(r.size());
  for (const Row& row : r) taps.push_back({row.delay, std::pow(10.0, row.power_db / 10.0), row.specular});
  const bool rescale_k = tdl_has_los(p) && k_factor_db > -50.0;
  if (rescale_k) {
    // K1 = specular / Rayleigh tap at delay 0 (the tables' definition).
    double rayleigh0 = 0.0;
    for (const TdlTap& t : taps)
      if (!t.specular && t.delay_s == 0.0) rayleigh0 += t.power;
    for (TdlTap& t : taps)
      if (t.specular) t.power = rayleigh0 * std::pow(10.0, k_factor_db / 10.0);
  }
  double sum = 0.0;
  for (const TdlTap& t : taps) sum += t.power;
  for (TdlTap& t : taps) t.power /= sum;
  double unit = 1.0;  // §7.7.3: τ = τ_model·DS (the tables are normalised to rms DS 1)
  if (rescale_k) {
    std::vector<double> d, w;
    for (const TdlTap& t : taps) {
      d.push_back(t.delay_s);
      w.push_back(t.power);
    }
    unit = rms_delay_spread_s(d, w);
  }
  for (TdlTap& t : taps) t.delay_s *= ds_s / unit;
  return taps;
}

}  // namespace nr5g::gnb_emulator
