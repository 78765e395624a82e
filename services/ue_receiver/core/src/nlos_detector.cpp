#include "nr5g/ue_receiver/nlos_detector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace nr5g::ue_receiver {

const char* const kNlosFeatureNames[NlosDetectorConfig::kFeatures] = {
    "first_path_rel_db", "strongest_delay_ns", "rms_delay_spread_ns", "log10_kurtosis", "snr_out_db"};

NlosFeatures nlos_features(const NlosEvidence& e, double snr_out_db) {
  NlosFeatures x;
  x.f[0] = e.first_path_rel_db;
  x.f[1] = 1e9 * e.strongest_delay_s;
  x.f[2] = 1e9 * e.rms_delay_spread_s;
  x.f[3] = std::log10(std::max(e.kurtosis, 1e-3));
  x.f[4] = snr_out_db;
  return x;
}

double nlos_score(const NlosEvidence& e, double snr_out_db, const NlosDetectorConfig& cfg) {
  if (!cfg.enabled || !e.valid() || !std::isfinite(e.rms_delay_spread_s) || !std::isfinite(e.kurtosis) ||
      !std::isfinite(snr_out_db))
    return std::numeric_limits<double>::quiet_NaN();
  const NlosFeatures x = nlos_features(e, snr_out_db);
  double z = cfg.intercept;
  for (int i = 0; i < NlosDetectorConfig::kFeatures; ++i) z += cfg.weights[i] * x.f[i];
  return 1.0 / (1.0 + std::exp(-std::clamp(z, -700.0, 700.0)));
}

}  // namespace nr5g::ue_receiver
