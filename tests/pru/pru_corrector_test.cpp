// The pru core against the emulator's truth: on a clean world the corrections
// recover the injected sync error + Tx TEG (relative: up to one common term)
// within their σ; the filter follows a drift; bad ranges are not used.
#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "nr5g/gnb_emulator/gnb_emulator.hpp"
#include "nr5g/gnb_emulator/gnb_node.hpp"
#include "nr5g/pru/pru_corrector.hpp"
#include "nr5g/radio/numerology.hpp"
#include "pru_world.hpp"

using namespace nr5g;

namespace {

constexpr double kC = radio::kSpeedOfLight_mps;

struct Observed {
  std::vector<radio::PruCorrections> sets;
  std::vector<std::map<uint32_t, double>> truth_m;  // sync + Tx TEG per gNB at each set
  std::vector<pru::PruEpochResult> results;
};

/// The PRU observed every `every` epochs for `n` of its epochs; the UE's
/// epoch emulated first each time (the sync error is the UE's).
Observed observe(const pipeline::RunConfig& run, int n, int every = 25) {
  gnb_emulator::GnbEmulator emu(run.radio, run.cells, run.channel);
  emu.add_pru(run.pru.id, run.pru.surveyed_position_m);  // no survey error: the surveyed point is true
  pru::PruCorrector pru(run.radio, run.rx, run.pru);
  pru.set_cells(run.cells);
  Observed out;
  for (int j = 0; j < n; ++j) {
    const int64_t k = static_cast<int64_t>(j) * every;
    const int64_t t = k * emu.epoch_period_ns();
    emu.epoch(k, t, {20, 10, 1});
    const auto obs = emu.pru_epoch(k, t);
    out.results.push_back(pru.epoch(t, obs));
    out.sets.push_back(out.results.back().corrections);
    std::map<uint32_t, double> truth;
    for (std::size_t i = 0; i < run.cells.size(); ++i)
      truth[run.cells[i].gnb_id] = kC * (emu.sync_error_s(i) + emu.tx_teg_s(i));
    out.truth_m.push_back(truth);
  }
  return out;
}

/// The corrections' error against the truth with the common term removed
/// (the mean over the corrected gNBs), per gNB.
std::map<uint32_t, double> relative_error(const radio::PruCorrections& c, const std::map<uint32_t, double>& truth) {
  double mean = 0.0;
  for (const auto& g : c.gnbs) mean += g.correction_m - truth.at(g.gnb_id);
  mean /= static_cast<double>(c.gnbs.size());
  std::map<uint32_t, double> e;
  for (const auto& g : c.gnbs) e[g.gnb_id] = g.correction_m - truth.at(g.gnb_id) - mean;
  return e;
}

}  // namespace

TEST(PruCorrector, RecoversSyncErrorAndTxTegWithinSigmaOnACleanWorld) {
  const auto run = pru::test::world();
  const Observed r = observe(run, 40);
  const auto& last = r.sets.back();
  ASSERT_EQ(last.gnbs.size(), run.cells.size());
  // The errors to remove are large: their spread over the gNBs is ~0.85 m.
  double spread = 0.0, mean = 0.0;
  for (const auto& [id, v] : r.truth_m.back()) mean += v / 5.0;
  for (const auto& [id, v] : r.truth_m.back()) spread = std::max(spread, std::abs(v - mean));
  EXPECT_GT(spread, 0.3);
  const auto e = relative_error(last, r.truth_m.back());
  for (const auto& g : last.gnbs) {
    EXPECT_EQ(g.epochs_used, 40u) << g.gnb_id;
    EXPECT_LT(std::abs(e.at(g.gnb_id)), 3.0 * g.sigma_m) << "gNB " << g.gnb_id << " σ " << g.sigma_m;
    EXPECT_LT(std::abs(e.at(g.gnb_id)), 0.15) << g.gnb_id;
    EXPECT_LT(g.sigma_m, 0.5) << "the filter has converged";
  }
  // The PRU's own clock (σ 19 ns ≈ 5.7 m, τ 1 s: metres between its 1 Hz
  // epochs) is removed: the corrections' mean barely moves epoch to epoch.
  double ss = 0.0;
  int n = 0;
  for (std::size_t j = 21; j < r.sets.size(); ++j) {
    double a = 0.0, b = 0.0;
    for (const auto& g : r.sets[j].gnbs) a += g.correction_m / 5.0;
    for (const auto& g : r.sets[j - 1].gnbs) b += g.correction_m / 5.0;
    ss += (a - b) * (a - b);
    ++n;
  }
  EXPECT_LT(std::sqrt(ss / n), 0.1) << "the PRU's clock leaks into the corrections";
}

TEST(PruCorrector, FollowsTheDrift) {
  // A fast drift (5 ns, τ 40 s) in measurement mode (cheap): the filter keeps
  // up, where the corrections of its first 10 s would not.
  const auto run = pru::test::world(
      "channel: {mode: measurement, sync_error: {static_sigma_ns: 2, drift_sigma_ns: 5, drift_time_constant_s: 40}}\n"
      "pru: {filter: {drift_sigma_m: 1.5, drift_time_constant_s: 40}}");
  const Observed r = observe(run, 150);
  double ss_track = 0.0, ss_frozen = 0.0;
  int n = 0;
  for (std::size_t j = 100; j < r.sets.size(); ++j) {
    const auto e = relative_error(r.sets[j], r.truth_m[j]);
    // The set of epoch 10 applied now (its error against today's truth).
    radio::PruCorrections frozen = r.sets[10];
    const auto f = relative_error(frozen, r.truth_m[j]);
    for (const auto& [id, v] : e) {
      ss_track += v * v;
      ss_frozen += f.at(id) * f.at(id);
      ++n;
    }
  }
  const double rms_track = std::sqrt(ss_track / n), rms_frozen = std::sqrt(ss_frozen / n);
  EXPECT_LT(rms_track, 0.4);
  EXPECT_LT(rms_track, 0.5 * rms_frozen) << "tracking " << rms_track << " m, frozen " << rms_frozen << " m";
}

TEST(PruCorrector, BadRangesAreNotUsedWithANamedReason) {
  const auto run = pru::test::world("channel: {mode: measurement}");
  gnb_emulator::GnbEmulator emu(run.radio, run.cells, run.channel);
  emu.add_pru(run.pru.id, run.pru.surveyed_position_m);
  pru::PruCorrector pru(run.radio, run.rx, run.pru);
  pru.set_cells(run.cells);
  for (int64_t k = 0; k < 10; ++k) {
    emu.epoch(k, k * emu.epoch_period_ns(), {0, 0, 1});
    auto obs = emu.pru_epoch(k, k * emu.epoch_period_ns());
    if (k == 5) {
      obs[0].toa_s = std::nan("");  // NaN: the receiver core refuses it
      obs[1].gnb_id = 77;           // unknown gNB
      obs[2].toa_s += 20.0 / kC;    // 20 m off: the innovation gate
    }
    const auto res = pru.epoch(k * emu.epoch_period_ns(), obs);
    if (k != 5) {
      EXPECT_TRUE(res.updated) << k;
      continue;
    }
    EXPECT_EQ(res.ranges[0].reason, pru::PruReject::Receiver);
    EXPECT_EQ(res.ranges[0].receiver, ue_receiver::RejectReason::NonFinite);
    EXPECT_EQ(res.ranges[1].receiver, ue_receiver::RejectReason::UnknownGnb);
    EXPECT_EQ(res.ranges[2].reason, pru::PruReject::Innovation);
    // 2 usable ranges < min_gnbs 3: nothing updated, the old corrections stay.
    EXPECT_FALSE(res.updated);
    EXPECT_EQ(res.ranges[3].reason, pru::PruReject::TooFewGnbs);
    for (const auto& g : res.corrections.gnbs) EXPECT_EQ(g.epochs_used, 5u);
  }
  EXPECT_STREQ(pru::to_string(pru::PruReject::Innovation), "innovation");
  EXPECT_EQ(pru.rejects()[static_cast<std::size_t>(pru::PruReject::Innovation)], 1u);
}

TEST(PruCorrector, ConfigIsStrict) {
  EXPECT_THROW(pru::test::world("pru: {filter: {drift_sigma: 1}}"), config::ConfigError);  // unknown key
  EXPECT_THROW(pru::test::world("pru: {id: 1}"), config::ConfigError);                     // the robot's id
  try {
    pru::test::world("pru: {gate: {min_gnbs: 1}}");
    FAIL();
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("pru.gate.min_gnbs"), std::string::npos) << e.what();
  }
}
