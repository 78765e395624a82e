// TR 38.901 §7.7.2 tapped-delay-line profiles TDL-A..E (Tables 7.7.2-1..5):
// normalised delays (units of the rms delay spread) and powers, scaled to a
// delay spread per §7.7.3 and, for the LoS profiles, to a K-factor.
#pragma once

#include <string>
#include <vector>

namespace nr5g::gnb_emulator {

enum class TdlProfile { A, B, C, D, E };
TdlProfile tdl_profile_from_string(const std::string& name);  // tdl_a ... tdl_e
const char* to_string(TdlProfile p);
/// TDL-D and TDL-E have a specular LoS first tap; A, B, C are NLoS (all Rayleigh).
bool tdl_has_los(TdlProfile p);
/// K1 of the LoS profiles (specular over the Rayleigh tap at delay 0): D 13.3 dB, E 22 dB.
double tdl_k_factor_db(TdlProfile p);

/// One tap of a scaled profile: delay after the first tap (s), mean power as
/// a fraction of the whole profile's (the powers sum to 1), specular (LoS,
/// deterministic amplitude) or Rayleigh.
struct TdlTap {
  double delay_s = 0.0;
  double power = 0.0;
  bool specular = false;
};

/// The profile with delays τ_n·DS (§7.7.3) and powers normalised to a sum of
/// 1. k_factor_db > -50 (LoS profiles only) sets K1: the specular tap's power
/// over the Rayleigh power at delay 0, the other taps keep their relative
/// powers; the delays are then rescaled so that the profile's rms delay
/// spread is still ds_s (§7.7.6 keeps the DS when it scales K).
std::vector<TdlTap> scaled_tdl(TdlProfile p, double ds_s, double k_factor_db = -100.0);

/// A LoS profile (from scaled_tdl, any DS) with the Ricean K-factor of the
/// whole channel set to k_db - the K of TR 38.901 Table 7.5-6: the specular
/// tap carries K/(1 + K) of the power, the Rayleigh taps keep their relative
/// powers in the rest - and the delays rescaled to keep the rms delay spread.
std::vector<TdlTap> with_channel_k_factor(const std::vector<TdlTap>& taps, double k_db);

/// Power-weighted rms delay spread of taps (delays s, powers any scale).
double rms_delay_spread_s(const std::vector<double>& delays_s, const std::vector<double>& powers);

}  // namespace nr5g::gnb_emulator
