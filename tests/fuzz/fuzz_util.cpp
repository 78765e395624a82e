#include "fuzz_run.hpp"

#include <mutex>

#include "nr5g/common/log.hpp"

namespace nr5g::fuzz {

const pipeline::RunConfig& run_config(const std::string& scenario, const std::string& profile) {
  static std::map<std::string, pipeline::RunConfig> runs;
  static std::once_flag quiet;
  std::call_once(quiet, [] { spdlog::set_level(spdlog::level::off); });
  const std::string key = scenario + "/" + profile;
  auto it = runs.find(key);
  if (it == runs.end()) it = runs.emplace(key, pipeline::load_run_config(scenario, profile)).first;
  return it->second;
}

}  // namespace nr5g::fuzz
