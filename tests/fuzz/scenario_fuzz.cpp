// Harness scenario: the scenario/config parser on any YAML text. The input
// is written as a scenario file into a directory holding copies of
// config/scenarios (so `base:` layering reaches real files, and itself),
// then load_run_config() parses every section of it, as every process does
// at start. Invariant: it succeeds or throws config::ConfigError (the
// documented error naming file and key); any other exception, crash or UB
// is a finding.
#include <unistd.h>
#include <filesystem>
#include <fstream>

#include "fuzz_run.hpp"
#include "nr5g/common/config.hpp"

namespace {

std::string scenario_dir() {
  static const std::string d = [] {
    namespace fs = std::filesystem;
    const auto p = fs::temp_directory_path() / ("nr5g_fuzz_scenario_" + std::to_string(getpid()));
    fs::create_directories(p);
    fs::copy(fs::path(NR5G_SOURCE_DIR) / "config" / "scenarios", p,
             fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    return p.string();
  }();
  return d;
}

}  // namespace

NR5G_FUZZ_TARGET(scenario) {
  using namespace nr5g;
  (void)fuzz::run_config("smoke", "default");  // quiet logs
  const std::string path = scenario_dir() + "/fuzz.yaml";
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  try {
    (void)pipeline::load_run_config(path, (size & 1) ? "paper" : "default");
  } catch (const config::ConfigError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "not a ConfigError: %s\n", e.what());
    NR5G_FUZZ_REQUIRE(!"load_run_config threw something else than config::ConfigError");
  }
  return 0;
}
