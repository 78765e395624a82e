// REM layers: the prior equals the emulator's deterministic RSSI, input
// validation, tiles, exports, the BEB's pose buffer and solve cadence.
#include <gtest/gtest.h>
#include "nr5g/common/scenario.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>

#include "rem_test_util.hpp"

using namespace nr5g;
using namespace nr5g::rem_mapper;
using nr5g::rem_mapper::test::Scene;

namespace {

bool same_tile(const TileView& a, const TileView& b) {
  return a.width == b.width && a.height == b.height && a.x0 == b.x0 && a.y0 == b.y0 &&
         a.mean_dbm.size() == b.mean_dbm.size() &&
         std::memcmp(a.mean_dbm.data(), b.mean_dbm.data(), a.mean_dbm.size() * 4) == 0 &&
         std::memcmp(a.var_db2.data(), b.var_db2.data(), a.var_db2.size() * 4) == 0 && a.count == b.count;
}

}  // namespace

TEST(RemConfig, ParsesEveryScenarioAndRejectsUnknownKeys) {
  for (const char* name : {"smoke", "paper_fr1", "paper_fr2", "field_fr1", "field_fr2", "rma_fr1", "rma_fr2"}) {
    const config::Node root = load_scenario(name, "default").root;
    const RemConfig c = parse_rem_config(root);
    EXPECT_EQ(c.profile, Profile::Default) << name;
    EXPECT_GT(c.rssi_sigma_db, 0.0);
    // The paper profile selects the GA and IDW.
    const config::Node paper = load_scenario(name, "paper").root;
    const RemConfig p = parse_rem_config(paper);
    EXPECT_EQ(p.profile, Profile::Paper) << name;
    EXPECT_EQ(p.interpolator, Interpolator::Idw) << name;
  }
  const config::Node field = load_scenario("field_fr1", "default").root;
  const RemConfig f = parse_rem_config(field);
  EXPECT_EQ(f.path_loss, radio::PathLossModel::RmaLos);  // rem_mapper.path_loss: the prior it states
  EXPECT_NEAR(f.tap_power_linear, 1.0 + std::pow(10, -0.8) + std::pow(10, -1.2) + std::pow(10, -1.8), 1e-12);
  const config::Node bad = config::Node::from_string("rem_mapper: {resolutoin_m: 2}\n");
  EXPECT_THROW(parse_rem_config(bad), config::ConfigError);
  const config::Node range = config::Node::from_string("rem_mapper: {solver: {search_radius_m: -1}}\n");
  try {
    parse_rem_config(range);
    FAIL() << "no error";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("rem_mapper.solver.search_radius_m"), std::string::npos) << e.what();
  }
}

TEST(RadioMap, AutoAreaCoversGnbsAndField) {
  Scene s = test::small_setup();
  s.cfg.area_auto = true;
  const RadioMap map(s.cfg, s.radio, s.cells);
  const GridSpec& g = map.grid();
  for (const auto& c : s.cells) EXPECT_TRUE(g.contains(c.p_GinW.x(), c.p_GinW.y()));
  EXPECT_LE(g.origin_x_m, -800 - s.cfg.margin_m + 1e-9);
  EXPECT_EQ(map.gnb_ids(), (std::vector<uint32_t>{1, 2, 3, 4, 5}));
}

TEST(RadioMap, NoiseFreeFieldEqualsTheModelAndVarianceShrinksWhereMeasured) {
  for (Interpolator interp : {Interpolator::Kriging, Interpolator::Idw}) {
    Scene s = test::small_setup();
    s.cfg.interpolator = interp;
    // A 4 dB prior: IDW trusts a single 2 dB sample almost fully, so its
    // variance only drops below a prior larger than the noise.
    s.cfg.kriging_sigma_db = 4.0;
    RadioMap map(s.cfg, s.radio, s.cells);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-100.0, 100.0);
    std::vector<std::pair<double, double>> pts;
    for (int i = 0; i < 2000; ++i) {
      const double x = u(rng), y = u(rng);
      pts.emplace_back(x, y);
      for (const auto& c : s.cells)
        ASSERT_EQ(map.add(c.gnb_id, {x, y, 0.0}, test::emulator_rssi_dbm(s, c, x, y, s.cfg.ue_height_m)), Reject::None);
    }
    const GridSpec& g = map.grid();
    double worst = 0.0;
    int shrunk = 0, measured = 0;
    for (const auto& c : s.cells)
      for (uint32_t iy = 0; iy < g.height; ++iy)
        for (uint32_t ix = 0; ix < g.width; ++ix) {
          double var = 0;
          uint32_t n = 0;
          const double m = map.cell_mean_dbm(c.gnb_id, ix, iy, &var, &n);
          worst = std::max(
              worst, std::abs(m - test::emulator_rssi_dbm(s, c, g.cell_x_m(ix), g.cell_y_m(iy), s.cfg.ue_height_m)));
          if (n > 0) {
            ++measured;
            if (var < 0.5 * map.prior_var_db2(c.gnb_id)) ++shrunk;
          }
        }
    EXPECT_LT(worst, 1e-9) << to_string(interp);
    EXPECT_GT(measured, 5 * 1000);
    EXPECT_EQ(shrunk, measured) << to_string(interp);
    // The bilinear prediction off the cell centres is the model too.
    for (int i = 0; i < 50; ++i) {
      const auto& c = s.cells[static_cast<std::size_t>(i % 5)];
      EXPECT_NEAR(
          map.predict_dbm(c.gnb_id, pts[static_cast<std::size_t>(i)].first, pts[static_cast<std::size_t>(i)].second),
          test::emulator_rssi_dbm(s, c, pts[static_cast<std::size_t>(i)].first, pts[static_cast<std::size_t>(i)].second,
                                  s.cfg.ue_height_m),
          1e-9);
    }
    EXPECT_EQ(map.counters().accepted, 2000u * 5u);
  }
}

TEST(RadioMap, RejectsInvalidInputCountsItAndKeepsTheMap) {
  const Scene s = test::small_setup();
  RadioMap map(s.cfg, s.radio, s.cells);
  ASSERT_EQ(map.add(1, {10, 10, 1}, -70.0), Reject::None);
  const uint64_t v = map.version();
  const auto tiles = map.all_tiles();
  std::vector<TileView> before;
  for (const auto& [id, t] : tiles) before.push_back(map.tile(id, t));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(map.add(1, {10, 10, 1}, nan), Reject::NotFinite);
  EXPECT_EQ(map.add(1, {10, 10, 1}, inf), Reject::NotFinite);
  EXPECT_EQ(map.add(1, {10, 10, 1}, -inf), Reject::NotFinite);
  EXPECT_EQ(map.add(1, {nan, 10, 1}, -70.0), Reject::NotFinite);
  EXPECT_EQ(map.add(1, {10, inf, 1}, -70.0), Reject::NotFinite);
  EXPECT_EQ(map.add(1, {10, 10, 1}, 5.0), Reject::OutOfRange);
  EXPECT_EQ(map.add(1, {10, 10, 1}, -170.0), Reject::OutOfRange);
  EXPECT_EQ(map.add(99, {10, 10, 1}, -70.0), Reject::UnknownGnb);
  EXPECT_EQ(map.add(1, {500, 10, 1}, -70.0), Reject::OutsideArea);
  EXPECT_EQ(map.add(1, {100.0, 0, 1}, -70.0), Reject::OutsideArea);  // the upper edge is outside
  const Counters& c = map.counters();
  EXPECT_EQ(c.accepted, 1u);
  EXPECT_EQ(c.not_finite, 5u);
  EXPECT_EQ(c.out_of_range, 2u);
  EXPECT_EQ(c.unknown_gnb, 1u);
  EXPECT_EQ(c.outside_area, 2u);
  EXPECT_NE(c.summary().find("outside_area 2"), std::string::npos);
  EXPECT_EQ(map.version(), v);
  for (std::size_t i = 0; i < tiles.size(); ++i)
    EXPECT_TRUE(same_tile(before[i], map.tile(tiles[i].first, tiles[i].second)));
  EXPECT_TRUE(std::isnan(map.predict_dbm(99, 0, 0)));
  EXPECT_EQ(map.tile(99, 0).width, 0u);
}

TEST(RadioMap, TracksDirtyTilesAndCutsTheGridIntoTiles) {
  Scene s = test::small_setup();
  s.cfg.interpolator = Interpolator::Idw;
  s.cfg.idw_radius_m = 10.0;
  RadioMap map(s.cfg, s.radio, s.cells);
  const GridSpec& g = map.grid();
  ASSERT_EQ(g.width, 40u);
  ASSERT_EQ(g.tiles_x(), 3u);                         // 16 + 16 + 8
  EXPECT_EQ(map.take_dirty_tiles().size(), 5u * 9u);  // all new at start
  EXPECT_TRUE(map.take_dirty_tiles().empty());
  // A measurement in the middle of tile (1, 1), far from its edges.
  ASSERT_EQ(map.add(3, {-100 + 24 * 5 + 2.5, -100 + 24 * 5 + 2.5, 1}, -80.0), Reject::None);
  const auto d = map.take_dirty_tiles();
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0], (std::pair<uint32_t, uint32_t>{3, 4}));
  const TileView t = map.tile(3, 4);
  EXPECT_EQ(t.x0, 16u);
  EXPECT_EQ(t.y0, 16u);
  EXPECT_EQ(t.count[8 * 16 + 8], 1u);
  const TileView edge = map.tile(3, 8);
  EXPECT_EQ(edge.width, 8u);
  EXPECT_EQ(edge.height, 8u);
  EXPECT_EQ(edge.mean_dbm.size(), 64u);
}

TEST(RadioMap, CountSaturatesInTheTileView) {
  Scene s = test::small_setup();
  s.cfg.interpolator = Interpolator::Idw;
  RadioMap map(s.cfg, s.radio, s.cells);
  for (int i = 0; i < 70000; ++i) map.add(1, {2.5, 2.5, 1}, -75.0);
  const TileView t = map.tile(1, 4);
  uint32_t n = 0;
  map.cell_mean_dbm(1, 20, 20, nullptr, &n);
  EXPECT_EQ(n, 70000u);
  EXPECT_EQ(t.count[4 * 16 + 4], 65535u);
}

TEST(RemExports, WritesPerGnbAndGlobalCsv) {
  const Scene s = test::small_setup();
  RadioMap map(s.cfg, s.radio, s.cells);
  map.add(2, {0, 0, 1}, -80);
  const std::string dir = ::testing::TempDir() + "/rem_exports";
  std::string err;
  ASSERT_TRUE(write_rem_exports(map, dir, &err)) << err;
  for (const char* f : {"rem_gnb1.csv", "rem_gnb5.csv", "rem_global.csv"}) {
    std::ifstream in(dir + "/" + f);
    ASSERT_TRUE(in) << f;
    std::string line;
    int rows = 0, comments = 0;
    std::size_t commas = 0;
    while (std::getline(in, line)) {
      if (line[0] == '#') {
        ++comments;
        continue;
      }
      ++rows;
      commas = static_cast<std::size_t>(std::count(line.begin(), line.end(), ','));
    }
    EXPECT_EQ(rows, 1600) << f;
    EXPECT_EQ(comments, std::string(f) == "rem_global.csv" ? 2 : 2);
    EXPECT_EQ(commas, std::string(f) == "rem_global.csv" ? 6u : 4u) << f;
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/rem_global.csv.part"));
}

TEST(RemMapper, UsesThePoseAtTheEpochAndCountsEpochsWithoutOne) {
  Scene s = test::small_setup();
  s.cfg.interpolator = Interpolator::Idw;
  nav::EkfConfig ekf;
  RemMapper bem(s.cfg, s.radio, s.cells, ekf, {0, 0, 1}, 1);
  RssiEpoch e;
  e.stamp_ns = 1'000'000'000;
  for (const auto& c : s.cells) e.rss.push_back({c.gnb_id, test::emulator_rssi_dbm(s, c, 10, 0, 1)});
  EXPECT_FALSE(bem.add_epoch(e).has_value());  // no localization yet
  EXPECT_EQ(bem.counters().no_pose, 1u);
  EXPECT_EQ(bem.counters().accepted, 0u);
  // Localizations at 0.995 s (x = 0) and 1.005 s (x = 20): interpolated x = 10.
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  bem.add_localization(995'000'000, {0, 0, 0}, q);
  bem.add_localization(1'005'000'000, {20, 0, 0}, q);
  const auto fix = bem.add_epoch(e);
  ASSERT_TRUE(fix.has_value());
  EXPECT_TRUE(fix->ok);
  EXPECT_EQ(fix->n_gnbs, 5u);
  EXPECT_LE(fix->p_BinW.head<2>().norm() - 10.0, s.cfg.search_radius_m);
  EXPECT_EQ(fix->cov(2, 2), s.cfg.z_variance_m2);
  EXPECT_EQ(bem.counters().accepted, 5u);
  uint32_t n = 0;
  const GridSpec& g = bem.map().grid();
  bem.map().cell_mean_dbm(1, static_cast<uint32_t>((10 - g.origin_x_m) / 5),
                          static_cast<uint32_t>((0 - g.origin_y_m) / 5), nullptr, &n);
  EXPECT_EQ(n, 1u);  // mapped at the interpolated antenna position (lever arm vertical)
  // Later than the last localization by more than max_pose_gap_s: dropped.
  e.stamp_ns = 1'300'000'000;
  EXPECT_FALSE(bem.add_epoch(e).has_value());
  EXPECT_EQ(bem.counters().no_pose, 2u);
  // Slightly later (matching localization not yet in): the latest pose.
  e.stamp_ns = 1'050'000'000;
  EXPECT_TRUE(bem.add_epoch(e).has_value());
  // Before the first localization, however close: none (a lockstep run
  // answers an epoch once the localization has reached it, and whether a
  // later first sample is in by then depends on timing).
  RemMapper early(s.cfg, s.radio, s.cells, ekf, {0, 0, 1}, 1);
  early.add_localization(1'005'000'000, {20, 0, 0}, q);
  e.stamp_ns = 1'000'000'000;
  EXPECT_FALSE(early.add_epoch(e).has_value());
  EXPECT_EQ(early.counters().no_pose, 1u);
  e.stamp_ns = 1'005'000'000;
  EXPECT_TRUE(early.add_epoch(e).has_value()) << "at the first localization's own stamp";
}

TEST(RemMapper, PaperProfileSolvesAtRssiPoseHzDefaultEveryEpoch) {
  for (Profile prof : {Profile::Default, Profile::Paper}) {
    Scene s = test::small_setup();
    s.cfg.profile = prof;
    s.cfg.ga_population = 40;  // speed
    RemMapper bem(s.cfg, s.radio, s.cells, nav::EkfConfig{}, {0, 0, 1}, 3);
    int fixes = 0;
    for (int k = 0; k <= 250; ++k) {  // 10 s at 25 Hz
      const time::Ns t = k * 40'000'000LL;
      bem.add_localization(t, {0.1 * k, 0, 0}, Eigen::Quaterniond::Identity());
      RssiEpoch e;
      e.stamp_ns = t;
      for (const auto& c : s.cells) e.rss.push_back({c.gnb_id, test::emulator_rssi_dbm(s, c, 0.1 * k, 0, 1)});
      const auto f = bem.add_epoch(e);
      if (f) {
        ++fixes;
        EXPECT_TRUE(f->p_BinW.allFinite());
      }
    }
    EXPECT_EQ(fixes, prof == Profile::Default ? 251 : 31) << to_string(prof);
    EXPECT_EQ(bem.counters().solves, static_cast<uint64_t>(fixes));
  }
}

// The paper tracker (GA + EKF) when the solve is behind the IMU (a busy
// machine): epochs handled 1 s after the IMU and odometry of their time. The
// EKF applies the GA fixes at their stamp and the tracker reports the state
// at the epoch, so the RSSI poses equal those of the run in step. Before
// (Ekf: fixes over 0.2 s late TooOld, the latest state reported) the
// tracker coasted and reported the pose 1 s later under the epoch's stamp.
TEST(RemMapper, PaperTrackerWithTheImuOneSecondAheadMatchesInStep) {
  struct Out {
    time::Ns t;
    Eigen::Vector3d p;
    Eigen::Matrix3d cov;
  };
  auto run = [](double imu_lead_s) {
    Scene s = test::small_setup();
    s.cfg.profile = Profile::Paper;
    s.cfg.ga_population = 40;  // speed
    RemMapper bem(s.cfg, s.radio, s.cells, nav::EkfConfig{}, {0, 0, 1}, 3);
    const double v = 1.0;  // straight along x at 1 m/s from x = -40
    auto x_at = [&](time::Ns t) { return -40.0 + v * time::to_sec(t); };
    const time::Ns lead = time::from_sec(imu_lead_s);
    time::Ns next_imu = 0;
    std::vector<Out> out;
    for (int k = 0; k <= 500; ++k) {  // 20 s of 25 Hz epochs
      const time::Ns t = k * 40'000'000LL;
      for (; next_imu <= t + lead; next_imu += 5'000'000) {
        nav::ImuSample imu;
        imu.stamp_ns = next_imu;
        imu.f_B = Eigen::Vector3d(0, 0, 9.80665);
        bem.add_imu(imu);
        if (next_imu % 20'000'000 == 0) {
          nav::OdomSample o;
          o.stamp_ns = next_imu;
          o.v_B = Eigen::Vector3d(v, 0, 0);
          o.v_sigma_mps = 0.05;
          bem.add_odom(o);
        }
      }
      bem.add_localization(t, {x_at(t), 0, 0}, Eigen::Quaterniond::Identity());
      RssiEpoch e;
      e.stamp_ns = t;
      for (const auto& c : s.cells) e.rss.push_back({c.gnb_id, test::emulator_rssi_dbm(s, c, x_at(t), 0, 1)});
      if (const auto f = bem.add_epoch(e)) out.push_back({f->stamp_ns, f->p_BinW, f->cov});
    }
    return out;
  };
  const auto in_step = run(0.0), ahead = run(1.0);
  ASSERT_EQ(in_step.size(), ahead.size());
  ASSERT_GT(in_step.size(), 50u);
  double worst = 0.0, sum2 = 0.0;
  for (std::size_t i = 0; i < in_step.size(); ++i) {
    EXPECT_EQ(in_step[i].t, ahead[i].t);
    worst = std::max(worst, (in_step[i].p - ahead[i].p).norm());
    const double err = in_step[i].p.x() - (-40.0 + time::to_sec(in_step[i].t));
    sum2 += err * err + in_step[i].p.y() * in_step[i].p.y();
  }
  std::printf("tracker: %zu RSSI poses, in-step 2D RMSE %.2f m, largest in-step vs 1 s ahead difference %.3g m\n",
              in_step.size(), std::sqrt(sum2 / static_cast<double>(in_step.size())), worst);
  EXPECT_LT(worst, 1e-9);
  // from the EKF, not the raw GA solution (whose z variance is z_variance_m2)
  EXPECT_NE(ahead.back().cov(2, 2), test::small_setup().cfg.z_variance_m2);
  EXPECT_LT(std::sqrt(sum2 / static_cast<double>(in_step.size())), 1.5);  // measured 0.99 m
}
