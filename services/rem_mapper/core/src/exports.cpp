// write_rem_exports: per-gNB REMs (Eq. 15) and the global REM M (Eq. 16) as
// CSV for numpy.loadtxt(path, delimiter=',') ('#' lines are comments).
#include <cstdio>
#include <filesystem>
#include <memory>

#include "nr5g/rem_mapper/rem_mapper.hpp"

namespace nr5g::rem_mapper {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

bool finish(File f, const std::string& part, const std::string& path, std::string* error) {
  const bool ok = std::ferror(f.get()) == 0 && std::fclose(f.release()) == 0;
  std::error_code ec;
  if (ok) std::filesystem::rename(part, path, ec);
  if (!ok || ec) {
    if (error) *error = "rem_mapper: writing " + path + " failed";
    std::filesystem::remove(part, ec);
    return false;
  }
  return true;
}

}  // namespace

bool write_rem_exports(const RadioMap& map, const std::string& dir, std::string* error) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    if (error) *error = "rem_mapper: cannot create " + dir + ": " + ec.message();
    return false;
  }
  const GridSpec& g = map.grid();
  const std::vector<uint32_t> ids = map.gnb_ids();
  for (uint32_t id : ids) {
    const std::string path = dir + "/rem_gnb" + std::to_string(id) + ".csv", part = path + ".part";
    File f(std::fopen(part.c_str(), "w"));
    if (!f) {
      if (error) *error = "rem_mapper: cannot create " + part;
      return false;
    }
    std::fprintf(f.get(), "# REM of gNB %u (paper Eq. 15): cell centres, %u x %u cells of %g m\n", id, g.width,
                 g.height, g.resolution_m);
    std::fprintf(f.get(), "# x_m,y_m,mean_dbm,var_db2,count\n");
    for (uint32_t iy = 0; iy < g.height; ++iy)
      for (uint32_t ix = 0; ix < g.width; ++ix) {
        double var = 0.0;
        uint32_t count = 0;
        const double mean = map.cell_mean_dbm(id, ix, iy, &var, &count);
        std::fprintf(f.get(), "%.3f,%.3f,%.4f,%.5g,%u\n", g.cell_x_m(ix), g.cell_y_m(iy), mean, var, count);
      }
    if (!finish(std::move(f), part, path, error)) return false;
  }
  const std::string path = dir + "/rem_global.csv", part = path + ".part";
  File f(std::fopen(part.c_str(), "w"));
  if (!f) {
    if (error) *error = "rem_mapper: cannot create " + part;
    return false;
  }
  std::fprintf(f.get(), "# global REM M (paper Eq. 16): one RSSI mean (dBm) per gNB and cell\n");
  std::fprintf(f.get(), "# x_m,y_m");
  for (uint32_t id : ids) std::fprintf(f.get(), ",rss_%u", id);
  std::fprintf(f.get(), "\n");
  for (uint32_t iy = 0; iy < g.height; ++iy)
    for (uint32_t ix = 0; ix < g.width; ++ix) {
      std::fprintf(f.get(), "%.3f,%.3f", g.cell_x_m(ix), g.cell_y_m(iy));
      for (uint32_t id : ids) std::fprintf(f.get(), ",%.4f", map.cell_mean_dbm(id, ix, iy));
      std::fprintf(f.get(), "\n");
    }
  return finish(std::move(f), part, path, error);
}

}  // namespace nr5g::rem_mapper
