// Path loss (TR 38.901 Table 7.4.1-1) and the paper's Eq. 13. Distances in
// metres, carrier in Hz (converted to GHz where the table uses GHz), dB out.
#pragma once

#include <string>

namespace nr5g::radio {

/// Paper Eq. 13 (UMa LoS PL1 alone): 28.0 + 22·log10(d) + 20·log10(fc/GHz).
/// d is the 3D distance, clamped to >= 1 m.
double uma_los_eq13_db(double d3d_m, double carrier_hz);

/// Full UMa LoS (PL1 below d′BP, PL2 above). h_ut is clamped to the model's
/// 1.5...22.5 m (at 1 m, h′UT = 0 and d′BP = 0) and d2D to >= 10 m; hE = 1 m.
double uma_los_db(double d2d_m, double h_bs_m, double h_ut_m, double carrier_hz);
/// UMa NLoS: max(UMa LoS, 13.54 + 39.08·log10(d3D) + 20·log10(fc) − 0.6·(hUT − 1.5)).
double uma_nlos_db(double d2d_m, double h_bs_m, double h_ut_m, double carrier_hz);
/// UMa LoS probability for hUT <= 13 m (TR 38.901 Table 7.4.2-1).
double uma_los_probability(double d2d_m);

/// RMa parameters: average building height h and street width W.
struct RmaEnvironment {
  double building_height_m = 5.0;
  double street_width_m = 20.0;
};
/// Full RMa LoS (PL1 below dBP = 2π·hBS·hUT·fc/c, PL2 above); d2D >= 10 m,
/// hUT clamped to 1...10 m, hBS to 10...150 m.
double rma_los_db(double d2d_m, double h_bs_m, double h_ut_m, double carrier_hz, const RmaEnvironment& env = {});
/// RMa NLoS: max(RMa LoS, PL′ of Table 7.4.1-1).
double rma_nlos_db(double d2d_m, double h_bs_m, double h_ut_m, double carrier_hz, const RmaEnvironment& env = {});
/// RMa LoS probability: 1 for d2D <= 10 m, else exp(−(d2D − 10)/1000).
double rma_los_probability(double d2d_m);

enum class PathLossModel { Eq13, UmaLos, UmaNlos, RmaLos, RmaNlos };
PathLossModel path_loss_model_from_string(const std::string& name);  // eq13, uma_los, ...
const char* to_string(PathLossModel m);

/// Dispatches on the model.
double path_loss_db(PathLossModel m, double d2d_m, double h_bs_m, double h_ut_m, double carrier_hz,
                    const RmaEnvironment& env = {});
/// Shadow-fading σ (dB) of the model at this distance (TR 38.901 Table 7.4.1-1;
/// Eq13 uses UMa LoS's 4 dB when shadowing is enabled).
double shadow_sigma_db(PathLossModel m, double d2d_m, double h_bs_m, double h_ut_m, double carrier_hz);
/// Shadow-fading decorrelation distance (TR 38.901 Table 7.5-6): UMa 37/50 m, RMa 37/120 m.
double shadow_correlation_m(PathLossModel m);

}  // namespace nr5g::radio
