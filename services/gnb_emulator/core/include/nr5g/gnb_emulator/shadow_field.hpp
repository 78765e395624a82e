// Spatially correlated log-normal shadowing as a sum of sinusoids: a Gaussian
// field (for many sinusoids) with the exponential autocorrelation
// exp(−d/d_corr) of TR 38.901 §7.5 (Table 7.5-6 gives d_corr). Continuous in
// position, so a robot revisiting a place sees the same shadowing (what makes
// a learnt REM informative on revisits).
#pragma once

#include <cstdint>
#include <vector>

namespace nr5g::gnb_emulator {

class ShadowField {
 public:
  ShadowField() = default;
  /// Wavenumbers k are drawn from the radial spectrum of the 2D exponential
  /// correlation, F(k) = 1 − 1/sqrt(1 + k²d²); directions and phases uniform.
  ShadowField(double sigma_db, double correlation_m, int n_sinusoids, uint64_t seed);
  /// Shadow fading in dB at (x, y) in W.
  double at(double x_m, double y_m) const;

 private:
  double amplitude_ = 0.0;
  std::vector<double> kx_, ky_, phase_;
};

}  // namespace nr5g::gnb_emulator
