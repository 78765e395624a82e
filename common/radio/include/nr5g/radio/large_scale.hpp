// TR 38.901 large-scale statistics the gNB emulator's 38.901 world draws from
// (docs/radio.md, "A TR 38.901 world"): LoS probability (Table 7.4.2-1), the
// LoS-state correlation distance (Table 7.6.3.1-2), the delay-spread and
// K-factor statistics and their correlation distances (Table 7.5-6), and the
// LoS / NLoS path-loss models of each environment (Table 7.4.1-1).
#pragma once

#include <string>

#include "nr5g/radio/path_loss.hpp"

namespace nr5g::radio {

/// The TR 38.901 scenario the statistics come from. RMa and UMa only (UMi,
/// InH, InF are not modelled).
enum class Environment { Rma, Uma };
Environment environment_from_string(const std::string& name);  // rma, uma
const char* to_string(Environment e);

/// Pr_LoS(d2D) of Table 7.4.2-1 (UMa for hUT <= 13 m).
double los_probability(Environment e, double d2d_m);
/// Correlation distance of the spatially consistent LoS state, Table 7.6.3.1-2:
/// RMa 60 m, UMa 50 m.
double los_state_correlation_m(Environment e);

/// A log-normal large-scale parameter: log10(X) ~ N(mu_lg, sigma_lg²), with
/// an exponential spatial correlation exp(−d/correlation_m).
struct LogNormalStats {
  double mu_lg = 0.0;
  double sigma_lg = 0.0;
  double correlation_m = 0.0;
};
/// lgDS = log10(DS/1 s) of Table 7.5-6 and the DS decorrelation distance.
/// RMa LoS −7.49/0.55 (50 m), NLoS −7.43/0.48 (36 m); UMa LoS
/// −6.955 − 0.0963·log10(fc)/0.66 (30 m), NLoS −6.28 − 0.204·log10(fc)/0.39
/// (40 m), fc in GHz and fc < 6 GHz taken as 6 GHz (note 6 of the table).
LogNormalStats delay_spread_stats(Environment e, bool los, double carrier_hz);

/// The Ricean K-factor (dB, normal) of LoS links, Table 7.5-6: RMa 7/4 dB
/// (40 m), UMa 9/3.5 dB (12 m).
struct KFactorStats {
  double mu_db = 0.0;
  double sigma_db = 0.0;
  double correlation_m = 0.0;
};
KFactorStats k_factor_stats(Environment e);

/// The environment's path-loss models of Table 7.4.1-1.
PathLossModel los_path_loss_model(Environment e);
PathLossModel nlos_path_loss_model(Environment e);

}  // namespace nr5g::radio
