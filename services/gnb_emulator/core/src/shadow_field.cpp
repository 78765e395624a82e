#include "nr5g/gnb_emulator/shadow_field.hpp"

#include <cmath>
#include <random>

namespace nr5g::gnb_emulator {

ShadowField::ShadowField(double sigma_db, double correlation_m, int n_sinusoids, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::size_t n = static_cast<std::size_t>(n_sinusoids);
  // E[Σ cos²] = n/2, so the amplitude σ·sqrt(2/n) gives variance σ².
  amplitude_ = sigma_db * std::sqrt(2.0 / static_cast<double>(n));
  kx_.resize(n);
  ky_.resize(n);
  phase_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    // Inverse CDF of p(k) = k·d²/(1 + k²d²)^{3/2}, whose Hankel transform is exp(−r/d).
    const double v = 1.0 - u(rng);
    const double k = std::sqrt(1.0 / (v * v) - 1.0) / correlation_m;
    const double th = 2.0 * M_PI * u(rng);
    kx_[i] = k * std::cos(th);
    ky_[i] = k * std::sin(th);
    phase_[i] = 2.0 * M_PI * u(rng);
  }
}

double ShadowField::at(double x_m, double y_m) const {
  double s = 0.0;
  for (std::size_t i = 0; i < kx_.size(); ++i) s += std::cos(kx_[i] * x_m + ky_[i] * y_m + phase_[i]);
  return amplitude_ * s;
}

}  // namespace nr5g::gnb_emulator
