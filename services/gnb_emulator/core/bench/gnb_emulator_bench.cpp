// gnb_emulator_bench: time per PRS epoch (5 gNBs) of GnbEmulator::epoch() for
// docs/radio.md (not a test). Epoch/<scenario>: shipped scenarios and the TR
// 38.901 test overlays (tests/gnb_emulator/rma_38901_*.yaml), the antenna
// moving 0.1 m per epoch along a line through the barn.
#include <benchmark/benchmark.h>

#include <string>

#include "nr5g/common/scenario.hpp"
#include "nr5g/gnb_emulator/gnb_emulator.hpp"

using namespace nr5g;

namespace {

void epoch(benchmark::State& state, const std::string& file) {
  const config::Node root = load_scenario(file, "default").root;
  const radio::RadioConfig radio = radio::parse_radio(root);
  gnb_emulator::GnbEmulator emu(radio, radio::parse_cells(root, radio), gnb_emulator::parse_channel(root));
  int64_t e = 0;
  for (auto _ : state) {
    const Eigen::Vector3d p(-30.0 + 0.1 * static_cast<double>(e % 600), 0.5, 1.0);
    auto obs = emu.epoch(e, e * emu.epoch_period_ns(), p);
    benchmark::DoNotOptimize(obs.data());
    ++e;
  }
}

const std::string kTests = NR5G_GNB_EMULATOR_TEST_DIR;

}  // namespace

BENCHMARK_CAPTURE(epoch, paper_fr1, std::string("paper_fr1"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(epoch, field_fr1, std::string("field_fr1"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(epoch, field_fr2, std::string("field_fr2"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(epoch, rma_38901_fr1, kTests + "/rma_38901_fr1.yaml")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(epoch, rma_38901_fr2, kTests + "/rma_38901_fr2.yaml")->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
