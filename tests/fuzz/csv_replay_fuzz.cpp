// Harness csv_replay: robot_sim's CSV replay reader (make_csv_replay_source,
// robot_sim --replay DIR) on any file contents. Records: tag % 3 picks the
// file (ground_truth.csv, imu.csv, wheel_odom.csv), the bytes are appended
// to it. Invariants: the reader throws std::runtime_error (naming file and
// line) or yields events in non-decreasing stamp order with finite values;
// at most as many events as lines.
#include <unistd.h>
#include <algorithm>
#include <filesystem>
#include <fstream>

#include "fuzz_run.hpp"
#include "nr5g/robot_sim/csv_log.hpp"

NR5G_FUZZ_TARGET(csv_replay) {
  using namespace nr5g;
  namespace fs = std::filesystem;
  static const std::string dir = [] {
    const auto p = fs::temp_directory_path() / ("nr5g_fuzz_csv_" + std::to_string(getpid()));
    fs::create_directories(p);
    return p.string();
  }();
  (void)fuzz::run_config("smoke", "default");  // quiet logs
  std::string files[3];
  fuzz::Records records(data, size);
  uint8_t tag;
  const uint8_t* b;
  std::size_t n;
  while (records.next(tag, b, n)) files[tag % 3].append(reinterpret_cast<const char*>(b), n);
  const char* names[3] = {"ground_truth.csv", "imu.csv", "wheel_odom.csv"};
  std::size_t lines = 0;
  for (int i = 0; i < 3; ++i) {
    std::ofstream(dir + "/" + names[i], std::ios::binary | std::ios::trunc) << files[i];
    lines += static_cast<std::size_t>(std::count(files[i].begin(), files[i].end(), '\n')) + 1;
  }
  try {
    auto src = sim::make_csv_replay_source(dir);
    time::Ns last = INT64_MIN;
    std::size_t events = 0;
    while (auto ev = src->next()) {
      const time::Ns t = sim::stamp_of(*ev);
      NR5G_FUZZ_REQUIRE(t >= last);
      last = t;
      NR5G_FUZZ_REQUIRE(++events <= lines);
      if (const auto* s = std::get_if<sim::TruthSample>(&*ev))
        NR5G_FUZZ_REQUIRE(fuzz::finite(s->p_BinW) && fuzz::finite(s->q_BtoW.coeffs()) && fuzz::finite(s->v_BinW));
      else if (const auto* i = std::get_if<nav::ImuSample>(&*ev))
        NR5G_FUZZ_REQUIRE(fuzz::finite(i->f_B) && fuzz::finite(i->w_B));
      else if (const auto* o = std::get_if<nav::OdomSample>(&*ev))
        NR5G_FUZZ_REQUIRE(fuzz::finite(o->v_B) && fuzz::finite(o->w_B) && std::isfinite(o->v_sigma_mps));
    }
  } catch (const std::runtime_error&) {
  }
  return 0;
}
