// A per-range NLoS detector on the ToA estimator's evidence (docs/radio.md,
// "NLoS evidence"): a logistic score
//   s = 1 / (1 + exp(-(b0 + Σ_i w_i·f_i)))
// on f1 the first path's power over the strongest's (dB), f2 the strongest
// path's delay after the first (ns), f3 the rms delay spread (ns), f4
// log10 of the CIR magnitude's kurtosis and f5 the estimated output SNR (dB:
// the fitted path(s) over the residual, so diffuse multipath lowers it as
// noise does). Its settings were fitted on the tuning seeds of rma_fr1 only
// (`nlos_evidence --fit`); the receiver never reads the emulator's truth.
#pragma once

#include "nr5g/ue_receiver/toa_estimator.hpp"

namespace nr5g::ue_receiver {

struct NlosDetectorConfig {
  static constexpr int kFeatures = 5;
  bool enabled = true;
  // Fitted on rma_fr1's tuning seeds 1-10 (docs/results/2026-12-18-nlos-evidence.md).
  // `build/bin/nlos_evidence -s rma_fr1 --set tuning --fit` (all 10 drops).
  double intercept = 16.483;
  double weights[kFeatures] = {0.24836, 0.0011225, -0.015272, 3.2794, -0.55761};  // per dB, ns, ns, decade, dB
  double flag_threshold = 0.5;  // score at or above: the range is flagged NLoS (MEAS_NLOS)
};

/// The names of f1..f5, as the `ue_receiver.nlos.logistic` keys spell them.
extern const char* const kNlosFeatureNames[NlosDetectorConfig::kFeatures];

/// The detector's input vector f1..f5 (above).
struct NlosFeatures {
  double f[NlosDetectorConfig::kFeatures] = {0.0, 0.0, 0.0, 0.0, 0.0};
};
NlosFeatures nlos_features(const NlosEvidence& e, double snr_out_db);

/// The score in [0, 1]; NaN when the detector is off or the evidence is not valid.
double nlos_score(const NlosEvidence& e, double snr_out_db, const NlosDetectorConfig& cfg);

}  // namespace nr5g::ue_receiver
