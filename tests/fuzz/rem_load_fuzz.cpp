// Harness rem_load: the REM persistence loader (RadioMap::load, what
// rem_mapper runs at start on --map) on any file content, against the smoke
// world's map (one, reset between inputs). Invariants: a refused file leaves the map as it was
// (version, measured cells); an accepted one holds only finite means and
// variances, and saving it and loading the bytes again gives the same bytes.
#include <unistd.h>
#include <filesystem>
#include <fstream>

#include "fuzz_run.hpp"
#include "nr5g/rem_mapper/rem_mapper.hpp"

namespace {

std::string tmp_file(const char* name) {
  static const std::string d = [] {
    const auto p = std::filesystem::temp_directory_path() / ("nr5g_fuzz_rem_" + std::to_string(getpid()));
    std::filesystem::create_directories(p);
    return p.string();
  }();
  return d + "/" + name;
}

}  // namespace

NR5G_FUZZ_TARGET(rem_load) {
  using namespace nr5g;
  const auto& run = fuzz::run_config("smoke", "default");
  // One map for every input (building one takes about a second): after an
  // accepted file it is reset by loading the empty map's own file.
  static rem_mapper::RadioMap map(run.rem, run.radio, run.cells);
  static const std::string empty_path = [] {
    const std::string p = tmp_file("empty.rem");
    std::ofstream(p, std::ios::binary | std::ios::trunc) << map.serialize();
    return p;
  }();
  const uint64_t version = map.version();
  const std::size_t cells = map.measured_cells();
  const std::string path = tmp_file("in.rem");
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  std::string error;
  if (!map.load(path, &error)) {
    NR5G_FUZZ_REQUIRE(!error.empty());
    NR5G_FUZZ_REQUIRE(map.version() == version && map.measured_cells() == cells);
    return 0;
  }
  const auto g = map.grid();
  for (const uint32_t gnb : map.gnb_ids())
    for (uint32_t iy = 0; iy < g.height; ++iy)
      for (uint32_t ix = 0; ix < g.width; ++ix) {
        double var = 0;
        uint32_t count = 0;
        const double mean = map.cell_mean_dbm(gnb, ix, iy, &var, &count);
        if (count) NR5G_FUZZ_REQUIRE(std::isfinite(mean) && std::isfinite(var) && var >= 0);
      }
  const std::string bytes = map.serialize();
  const std::string again_path = tmp_file("again.rem");
  std::ofstream(again_path, std::ios::binary | std::ios::trunc) << bytes;
  NR5G_FUZZ_REQUIRE(map.load(again_path, &error));
  NR5G_FUZZ_REQUIRE(map.serialize() == bytes);
  NR5G_FUZZ_REQUIRE(map.load(empty_path, &error) && map.measured_cells() == 0);
  return 0;
}
