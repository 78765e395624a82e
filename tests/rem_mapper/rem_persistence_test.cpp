// Map files: the round trip reproduces every tile bit for bit, foreign,
// truncated and corrupt files are refused with a message, the write is
// atomic (no .part left behind).
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "rem_test_util.hpp"

using namespace nr5g;
using namespace nr5g::rem_mapper;

namespace {

void fill(RadioMap& map, const test::Scene& s, uint64_t seed, int n) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-99.0, 99.0);
  std::normal_distribution<double> n01(0.0, 3.0);
  for (int i = 0; i < n; ++i) {
    const double x = u(rng), y = u(rng);
    for (const auto& c : s.cells) map.add(c.gnb_id, {x, y, 1}, test::emulator_rssi_dbm(s, c, x, y, 1.0) + n01(rng));
  }
}

bool tiles_equal(const RadioMap& a, const RadioMap& b) {
  for (const auto& [id, t] : a.all_tiles()) {
    const TileView x = a.tile(id, t), y = b.tile(id, t);
    if (x.mean_dbm.size() != y.mean_dbm.size() ||
        std::memcmp(x.mean_dbm.data(), y.mean_dbm.data(), 4 * x.mean_dbm.size()) != 0 ||
        std::memcmp(x.var_db2.data(), y.var_db2.data(), 4 * x.var_db2.size()) != 0 || x.count != y.count)
      return false;
  }
  return true;
}

std::string tmp(const std::string& name) { return ::testing::TempDir() + "/" + name; }

}  // namespace

TEST(RemPersistence, RoundTripReproducesEveryTileBitForBit) {
  for (Interpolator interp : {Interpolator::Kriging, Interpolator::Idw}) {
    test::Scene s = test::small_setup();
    s.cfg.interpolator = interp;
    RadioMap a(s.cfg, s.radio, s.cells);
    fill(a, s, 3, 400);
    // Read some tiles before saving (the cache is then partly fresh, partly stale).
    a.tile(1, 0);
    a.predict_dbm(2, 3.3, -7.7);
    const std::string path = tmp(std::string("map_") + to_string(interp) + ".rem");
    std::string err;
    ASSERT_TRUE(a.save(path, &err)) << err;
    EXPECT_FALSE(std::filesystem::exists(path + ".part"));
    // Sparse: header + 16 bytes per measured cell + checksum.
    const auto size = std::filesystem::file_size(path);
    EXPECT_LT(size, 600 + 16 * a.measured_cells() + 8);
    RadioMap b(s.cfg, s.radio, s.cells);
    fill(b, s, 99, 20);  // some other content: replaced by the file's
    const uint64_t v = b.version();
    ASSERT_TRUE(b.load(path, &err)) << err;
    EXPECT_GT(b.version(), v);
    EXPECT_EQ(b.measured_cells(), a.measured_cells());
    EXPECT_TRUE(tiles_equal(a, b)) << to_string(interp);
    EXPECT_EQ(b.take_dirty_tiles().size(), b.all_tiles().size());  // everything to republish
    // And the mapping continues identically after the reload.
    fill(a, s, 7, 50);
    fill(b, s, 7, 50);
    EXPECT_TRUE(tiles_equal(a, b));
  }
}

// The service takes the bytes under its lock and writes them outside it:
// the same file as save(), and a snapshot (later mapping does not change it).
TEST(RemPersistence, SerializedBytesWrittenLaterAreTheSnapshotSaveWouldWrite) {
  test::Scene s = test::small_setup();
  RadioMap a(s.cfg, s.radio, s.cells);
  fill(a, s, 3, 200);
  const std::string bytes = a.serialize();
  std::string err;
  ASSERT_TRUE(a.save(tmp("map_saved.rem"), &err)) << err;
  fill(a, s, 5, 100);  // the map moves on before the snapshot is written
  ASSERT_TRUE(nr5g::rem_mapper::write_map_file(tmp("map_snapshot.rem"), bytes, &err)) << err;
  std::ifstream saved(tmp("map_saved.rem"), std::ios::binary), snap(tmp("map_snapshot.rem"), std::ios::binary);
  const std::string a_bytes((std::istreambuf_iterator<char>(saved)), std::istreambuf_iterator<char>());
  const std::string b_bytes((std::istreambuf_iterator<char>(snap)), std::istreambuf_iterator<char>());
  EXPECT_EQ(a_bytes, bytes);
  EXPECT_EQ(b_bytes, bytes);
  RadioMap b(s.cfg, s.radio, s.cells);
  ASSERT_TRUE(b.load(tmp("map_snapshot.rem"), &err)) << err;
  EXPECT_LT(b.measured_cells(), a.measured_cells());  // the state at serialize(), not after
}

TEST(RemPersistence, RefusesAFileOfAnotherGridCellsOrConfig) {
  const test::Scene s = test::small_setup();
  RadioMap a(s.cfg, s.radio, s.cells);
  fill(a, s, 3, 50);
  const std::string path = tmp("foreign.rem");
  std::string err;
  ASSERT_TRUE(a.save(path, &err)) << err;

  test::Scene g = s;
  g.cfg.area_m[1] = 150;
  RadioMap mg(g.cfg, g.radio, g.cells);
  EXPECT_FALSE(mg.load(path, &err));
  EXPECT_NE(err.find("grid differs"), std::string::npos) << err;

  test::Scene c = s;
  c.cells[2].p_GinW.x() += 10;
  RadioMap mc(c.cfg, c.radio, c.cells);
  EXPECT_FALSE(mc.load(path, &err));
  EXPECT_NE(err.find("gNB 3 x"), std::string::npos) << err;

  test::Scene n = s;
  n.cells.pop_back();
  RadioMap mn(n.cfg, n.radio, n.cells);
  EXPECT_FALSE(mn.load(path, &err));
  EXPECT_NE(err.find("file has 5 gNBs, config 4"), std::string::npos) << err;

  test::Scene k = s;
  k.cfg.interpolator = Interpolator::Idw;
  RadioMap mk(k.cfg, k.radio, k.cells);
  fill(mk, k, 5, 10);
  const TileView before = mk.tile(1, 4);
  EXPECT_FALSE(mk.load(path, &err));
  EXPECT_NE(err.find("file interpolator=kriging vs config interpolator=idw"), std::string::npos) << err;
  EXPECT_EQ(mk.tile(1, 4).mean_dbm, before.mean_dbm);  // unchanged
}

TEST(RemPersistence, RefusesTruncatedAndCorruptFiles) {
  const test::Scene s = test::small_setup();
  RadioMap a(s.cfg, s.radio, s.cells);
  fill(a, s, 3, 50);
  const std::string path = tmp("good.rem");
  std::string err;
  ASSERT_TRUE(a.save(path, &err)) << err;
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  RadioMap b(s.cfg, s.radio, s.cells);
  for (std::size_t cut : {std::size_t{0}, std::size_t{5}, std::size_t{20}, bytes.size() / 2, bytes.size() - 1}) {
    const std::string p = tmp("cut.rem");
    std::ofstream(p, std::ios::binary) << bytes.substr(0, cut);
    EXPECT_FALSE(b.load(p, &err)) << cut;
    EXPECT_TRUE(err.find("truncated") != std::string::npos || err.find("magic") != std::string::npos)
        << cut << ": " << err;
  }
  std::string bad = bytes;
  bad[bad.size() - 20] = static_cast<char>(bad[bad.size() - 20] ^ 0x10);
  const std::string p = tmp("flip.rem");
  std::ofstream(p, std::ios::binary) << bad;
  EXPECT_FALSE(b.load(p, &err));
  EXPECT_NE(err.find("checksum"), std::string::npos) << err;
  EXPECT_FALSE(b.load(tmp("missing.rem"), &err));
  EXPECT_NE(err.find("cannot open"), std::string::npos) << err;
  EXPECT_EQ(b.measured_cells(), 0u);
}

TEST(RemPersistence, SaveFailsCleanlyInAMissingDirectory) {
  const test::Scene s = test::small_setup();
  const RadioMap a(s.cfg, s.radio, s.cells);
  std::string err;
  EXPECT_FALSE(a.save(tmp("no/such/dir/map.rem"), &err));
  EXPECT_NE(err.find("cannot create"), std::string::npos) << err;
}
