// Helpers shared by the tests of the radio kernel (tests/radio), gnb_emulator,
// ue_receiver and the pipeline's radio sections: the paper's layout, the
// shipped scenarios, a bare PRS observation and a single-path PRS synthesiser
// independent of the emulator. A target including this defines
// NR5G_SCENARIO_DIR (config/scenarios).
#pragma once

#include <cmath>
#include <complex>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nr5g/common/config.hpp"
#include "nr5g/common/scenario.hpp"
#include "nr5g/radio/cells.hpp"
#include "nr5g/radio/observation.hpp"
#include "nr5g/radio/prs.hpp"

namespace nr5g::radio::test {

/// Paper sec. 4: s1..s5 at 25 m.
inline std::vector<Eigen::Vector3d> paper_gnbs() {
  return {{800, -800, 25}, {-800, -800, 25}, {1000, 0, 25}, {-700, 700, 25}, {300, 900, 25}};
}

inline std::vector<CellConfig> paper_cells() {
  std::vector<CellConfig> cells;
  const auto g = paper_gnbs();
  for (std::size_t i = 0; i < g.size(); ++i) {
    CellConfig c;
    c.gnb_id = static_cast<uint32_t>(i + 1);
    c.p_GinW = g[i];
    c.n_id = static_cast<uint32_t>(101 + i);
    c.slot_offset = static_cast<uint32_t>(i);
    cells.push_back(c);
  }
  return cells;
}

inline config::Node scenario(const std::string& name) {
  // Through the loader: a scenario's `base:` file is merged under it.
  return load_scenario(std::string(NR5G_SCENARIO_DIR) + "/" + name, "default").root;
}

/// A shipped scenario with a YAML overlay merged over it (`radio: {prs: {comb: 4}}`).
inline config::Node scenario_with(const std::string& name, const std::string& overlay) {
  return scenario(name).merged_with(config::Node::from_string(overlay));
}

/// An observation of `gnb` at `epoch`, nothing else set (epoch scheduling and assembly).
inline PrsObservation obs(uint32_t gnb, int64_t epoch) {
  PrsObservation o;
  o.gnb_id = gnb;
  o.epoch_index = epoch;
  return o;
}

/// Y_k = a·exp(−j2π k Δf τ)·r_k + CN(0,1) with |a|² = SNR_out / N_RE.
inline std::vector<std::complex<float>> single_path(const std::vector<PrsRe>& ref, double scs_hz, double tau_s,
                                                    double snr_out_db, std::mt19937_64& rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> ph(0.0, 2.0 * M_PI);
  const double amp = std::sqrt(std::pow(10.0, 0.1 * snr_out_db) / static_cast<double>(ref.size()));
  const std::complex<double> a = std::polar(amp, ph(rng));
  std::vector<std::complex<float>> y(ref.size());
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const std::complex<double> h = a * std::polar(1.0, -2.0 * M_PI * ref[i].k * scs_hz * tau_s);
    const std::complex<double> r(ref[i].r.real(), ref[i].r.imag());
    const std::complex<double> v = h * r + std::complex<double>(n01(rng), n01(rng)) / std::sqrt(2.0);
    y[i] = {static_cast<float>(v.real()), static_cast<float>(v.imag())};
  }
  return y;
}

/// One path of multipath(): delay and complex amplitude per RE (|a|² = its SNR per RE).
struct TestPath {
  double tau_s = 0.0;
  std::complex<double> a;
};

/// Y_k = Σ_p a_p·exp(−j2π k Δf τ_p)·r_k + CN(0,1): several paths, one noise.
inline std::vector<std::complex<float>> multipath(const std::vector<PrsRe>& ref, double scs_hz,
                                                  const std::vector<TestPath>& paths, std::mt19937_64& rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<std::complex<float>> y(ref.size());
  for (std::size_t i = 0; i < ref.size(); ++i) {
    std::complex<double> h{};
    for (const TestPath& p : paths) h += p.a * std::polar(1.0, -2.0 * M_PI * ref[i].k * scs_hz * p.tau_s);
    const std::complex<double> r(ref[i].r.real(), ref[i].r.imag());
    const std::complex<double> v = h * r + std::complex<double>(n01(rng), n01(rng)) / std::sqrt(2.0);
    y[i] = {static_cast<float>(v.real()), static_cast<float>(v.imag())};
  }
  return y;
}

}  // namespace nr5g::radio::test
