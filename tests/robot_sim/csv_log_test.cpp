#include "nr5g/robot_sim/csv_log.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "nr5g/robot_sim/sim_source.hpp"

namespace nr5g::sim {
namespace {

namespace fs = std::filesystem;

// A fresh directory under the system temp dir, removed afterwards.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = fs::temp_directory_path() / ("nr5g_robot_sim_test_" + std::to_string(rd()));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string str() const { return path_.string(); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(path_ / name) << text; }

 private:
  fs::path path_;
};

// The first `until` of a source.
class Prefix final : public SensorSource {
 public:
  Prefix(std::unique_ptr<SensorSource> src, time::Ns until) : src_(std::move(src)), until_(until) {}
  std::optional<SensorEvent> next() override {
    auto e = src_->next();
    if (e && stamp_of(*e) > until_) return std::nullopt;
    return e;
  }

 private:
  std::unique_ptr<SensorSource> src_;
  time::Ns until_;
};

std::vector<SensorEvent> drain(SensorSource& src) {
  std::vector<SensorEvent> out;
  while (auto e = src.next()) out.push_back(*e);
  return out;
}

template <typename V>
bool bits(const V& a, const V& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

void expect_same(const SensorEvent& a, const SensorEvent& b, std::size_t i) {
  ASSERT_EQ(a.index(), b.index()) << "event " << i;
  ASSERT_EQ(stamp_of(a), stamp_of(b)) << "event " << i;
  if (const auto* t = std::get_if<TruthSample>(&a)) {
    const auto& u = std::get<TruthSample>(b);
    ASSERT_TRUE(bits(t->p_BinW, u.p_BinW) && bits(t->q_BtoW.coeffs(), u.q_BtoW.coeffs()) && bits(t->v_BinW, u.v_BinW) &&
                bits(t->w_BinB, u.w_BinB) && bits(t->a_BinW, u.a_BinW))
        << "truth event " << i;
  } else if (const auto* m = std::get_if<ImuSample>(&a)) {
    const auto& n = std::get<ImuSample>(b);
    ASSERT_TRUE(bits(m->f_B, n.f_B) && bits(m->w_B, n.w_B)) << "imu event " << i;
  } else {
    const auto& o = std::get<OdomSample>(a);
    const auto& p = std::get<OdomSample>(b);
    ASSERT_TRUE(bits(o.v_B, p.v_B) && bits(o.w_B, p.w_B) && o.v_sigma_mps == p.v_sigma_mps &&
                o.w_sigma_radps == p.w_sigma_radps)
        << "odom event " << i;
  }
}

TEST(CsvLog, WriteThenReplayReproducesEventsBitExactly) {
  const TempDir dir;
  const time::Ns until = time::from_sec(20.0);
  Prefix a(make_sim_source(RobotSimConfig{}), until), b(make_sim_source(RobotSimConfig{}), until);
  write_csv(dir.str(), a);
  const std::vector<SensorEvent> expected = drain(b);
  auto replay = make_csv_replay_source(dir.str());
  const std::vector<SensorEvent> got = drain(*replay);
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) expect_same(expected[i], got[i], i);
}

std::string error_of(const std::string& dir) {
  try {
    auto src = make_csv_replay_source(dir);
    while (src->next()) {
    }
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

void write_valid(const TempDir& d) {
  d.write("ground_truth.csv", std::string(kGroundTruthCsvHeader) + "\n0,0,0,0,0,0,0,1,0,0,0,0,0,0,0,0,0\n");
  d.write("imu.csv", std::string(kImuCsvHeader) + "\n0,0,0,9.8,0,0,0\n5000000,0,0,9.8,0,0,0\n");
  d.write("wheel_odom.csv", std::string(kWheelOdomCsvHeader) + "\n0,0,0,0,0,0,0,0.05,0.02\n");
}

TEST(CsvLog, ReplaysAHandWrittenLogInTimeOrder) {
  const TempDir d;
  write_valid(d);
  auto src = make_csv_replay_source(d.str());
  const auto ev = drain(*src);
  ASSERT_EQ(ev.size(), 4u);
  EXPECT_EQ(ev[0].index(), 0u);
  EXPECT_EQ(ev[1].index(), 1u);
  EXPECT_EQ(ev[2].index(), 2u);
  EXPECT_EQ(stamp_of(ev[3]), 5'000'000);
  EXPECT_DOUBLE_EQ(std::get<ImuSample>(ev[1]).f_B.z(), 9.8);
}

TEST(CsvLog, MalformedRowNamesFileAndLine) {
  const TempDir d;
  write_valid(d);
  d.write("imu.csv", std::string(kImuCsvHeader) + "\n0,0,0,9.8,0,0,0\n5000000,0,abc,9.8,0,0,0\n");
  const std::string e = error_of(d.str());
  EXPECT_NE(e.find("imu.csv:3"), std::string::npos) << e;
  EXPECT_NE(e.find("'abc'"), std::string::npos) << e;
}

TEST(CsvLog, WrongFieldCountNamesFileAndLine) {
  const TempDir d;
  write_valid(d);
  d.write("wheel_odom.csv", std::string(kWheelOdomCsvHeader) + "\n0,0,0,0\n");
  const std::string e = error_of(d.str());
  EXPECT_NE(e.find("wheel_odom.csv:2"), std::string::npos) << e;
  EXPECT_NE(e.find("expected 9 fields, got 4"), std::string::npos) << e;
}

TEST(CsvLog, WrongHeaderMissingFileAndBackwardsStampAreReported) {
  {
    const TempDir d;
    write_valid(d);
    d.write("ground_truth.csv", "t,x,y\n");
    const std::string e = error_of(d.str());
    EXPECT_NE(e.find("ground_truth.csv:1: wrong header"), std::string::npos) << e;
  }
  {
    const TempDir d;
    write_valid(d);
    fs::remove(fs::path(d.str()) / "wheel_odom.csv");
    const std::string e = error_of(d.str());
    EXPECT_NE(e.find("wheel_odom.csv: cannot open"), std::string::npos) << e;
  }
  {
    const TempDir d;
    write_valid(d);
    d.write("imu.csv", std::string(kImuCsvHeader) + "\n5000000,0,0,9.8,0,0,0\n0,0,0,9.8,0,0,0\n");
    const std::string e = error_of(d.str());
    EXPECT_NE(e.find("imu.csv:3: stamp_ns 0 goes backwards"), std::string::npos) << e;
  }
}

}  // namespace
}  // namespace nr5g::sim
