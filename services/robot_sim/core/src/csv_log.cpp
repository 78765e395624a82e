#include "nr5g/robot_sim/csv_log.hpp"

#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace nr5g::sim {

const char* const kGroundTruthCsvHeader = "stamp_ns,p_x,p_y,p_z,q_x,q_y,q_z,q_w,v_x,v_y,v_z,w_x,w_y,w_z,a_x,a_y,a_z";
const char* const kImuCsvHeader = "stamp_ns,f_x,f_y,f_z,w_x,w_y,w_z";
const char* const kWheelOdomCsvHeader = "stamp_ns,v_x,v_y,v_z,w_x,w_y,w_z,v_sigma_mps,w_sigma_radps";

namespace {

constexpr const char* kFiles[3] = {"ground_truth.csv", "imu.csv", "wheel_odom.csv"};
constexpr std::size_t kValues[3] = {16, 6, 8};  // numbers after stamp_ns

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

// One file of the log, read a row at a time.
class CsvStream {
 public:
  CsvStream(const std::string& dir, int kind) : kind_(kind) {
    path_ = (std::filesystem::path(dir) / kFiles[kind]).string();
    in_.open(path_);
    if (!in_) throw std::runtime_error(path_ + ": cannot open the file");
    const char* header = kind == 0 ? kGroundTruthCsvHeader : (kind == 1 ? kImuCsvHeader : kWheelOdomCsvHeader);
    std::string line;
    if (!std::getline(in_, line)) fail("empty file, expected the header '" + std::string(header) + "'", 1);
    line_ = 1;
    if (trim(line) != header) fail("wrong header '" + trim(line) + "', expected '" + std::string(header) + "'", 1);
    advance();
  }

  const std::optional<SensorEvent>& peek() const { return next_; }
  void advance() { next_ = read(); }

 private:
  [[noreturn]] void fail(const std::string& what, std::size_t line) const {
    throw std::runtime_error(path_ + ":" + std::to_string(line) + ": " + what);
  }

  std::optional<SensorEvent> read() {
    std::string line;
    while (std::getline(in_, line)) {
      ++line_;
      line = trim(line);
      if (line.empty()) continue;
      std::vector<std::string> fields;
      std::size_t pos = 0;
      while (true) {
        const std::size_t c = line.find(',', pos);
        fields.push_back(trim(line.substr(pos, c == std::string::npos ? std::string::npos : c - pos)));
        if (c == std::string::npos) break;
        pos = c + 1;
      }
      if (fields.size() != kValues[kind_] + 1)
        fail("expected " + std::to_string(kValues[kind_] + 1) + " fields, got " + std::to_string(fields.size()), line_);
      char* end = nullptr;
      errno = 0;
      const long long stamp = std::strtoll(fields[0].c_str(), &end, 10);
      if (fields[0].empty() || *end != '\0' || errno != 0)
        fail("stamp_ns '" + fields[0] + "' is not an integer", line_);
      if (have_last_ && stamp < last_stamp_)
        fail("stamp_ns " + std::to_string(stamp) + " goes backwards (previous " + std::to_string(last_stamp_) + ")",
             line_);
      have_last_ = true;
      last_stamp_ = stamp;
      double v[16];
      for (std::size_t i = 0; i < kValues[kind_]; ++i) {
        const std::string& f = fields[i + 1];
        end = nullptr;
        v[i] = std::strtod(f.c_str(), &end);
        if (f.empty() || *end != '\0' || !std::isfinite(v[i]))
          fail("field " + std::to_string(i + 2) + " '" + f + "' is not a finite number", line_);
      }
      const time::Ns t = static_cast<time::Ns>(stamp);
      if (kind_ == 0) {
        TruthSample s;
        s.stamp_ns = t;
        s.p_BinW = {v[0], v[1], v[2]};
        s.q_BtoW = Eigen::Quaterniond(v[6], v[3], v[4], v[5]);  // w, x, y, z
        if (std::abs(s.q_BtoW.norm() - 1.0) > 1e-6) fail("quaternion is not unit", line_);
        s.v_BinW = {v[7], v[8], v[9]};
        s.w_BinB = {v[10], v[11], v[12]};
        s.a_BinW = {v[13], v[14], v[15]};
        return SensorEvent(s);
      }
      if (kind_ == 1) {
        ImuSample s;
        s.stamp_ns = t;
        s.f_B = {v[0], v[1], v[2]};
        s.w_B = {v[3], v[4], v[5]};
        return SensorEvent(s);
      }
      OdomSample s;
      s.stamp_ns = t;
      s.v_B = {v[0], v[1], v[2]};
      s.w_B = {v[3], v[4], v[5]};
      s.v_sigma_mps = v[6];
      s.w_sigma_radps = v[7];
      if (!(s.v_sigma_mps > 0.0 && s.w_sigma_radps > 0.0)) fail("sigmas must be > 0", line_);
      return SensorEvent(s);
    }
    return std::nullopt;
  }

  int kind_;
  std::string path_;
  std::ifstream in_;
  std::size_t line_ = 0;
  bool have_last_ = false;
  long long last_stamp_ = 0;
  std::optional<SensorEvent> next_;
};

class CsvReplaySource final : public SensorSource {
 public:
  explicit CsvReplaySource(const std::string& dir)
      : streams_{CsvStream(dir, 0), CsvStream(dir, 1), CsvStream(dir, 2)} {}

  std::optional<SensorEvent> next() override {
    int best = -1;
    for (int i = 0; i < 3; ++i) {
      const auto& e = streams_[i].peek();
      if (e && (best < 0 || stamp_of(*e) < stamp_of(*streams_[best].peek()))) best = i;
    }
    if (best < 0) return std::nullopt;
    std::optional<SensorEvent> out = streams_[best].peek();
    streams_[best].advance();
    return out;
  }

 private:
  CsvStream streams_[3];
};

struct File {
  explicit File(const std::string& file) : path(file), f(std::fopen(file.c_str(), "w")) {
    if (!f) throw std::runtime_error(path + ": cannot open the file for writing");
  }
  ~File() {
    if (f) std::fclose(f);
  }
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  void close() {
    const bool bad = std::ferror(f) != 0;
    const int rc = std::fclose(f);
    f = nullptr;
    if (bad || rc != 0) throw std::runtime_error(path + ": write error");
  }
  std::string path;
  std::FILE* f;
};

void put3(std::FILE* f, const Eigen::Vector3d& v) { std::fprintf(f, ",%.17g,%.17g,%.17g", v.x(), v.y(), v.z()); }

}  // namespace

std::unique_ptr<SensorSource> make_csv_replay_source(const std::string& dir) {
  return std::make_unique<CsvReplaySource>(dir);
}

void write_csv(const std::string& dir, SensorSource& src) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir + ": cannot create the directory: " + ec.message());
  File gt((std::filesystem::path(dir) / kFiles[0]).string());
  File imu((std::filesystem::path(dir) / kFiles[1]).string());
  File odom((std::filesystem::path(dir) / kFiles[2]).string());
  std::fprintf(gt.f, "%s\n", kGroundTruthCsvHeader);
  std::fprintf(imu.f, "%s\n", kImuCsvHeader);
  std::fprintf(odom.f, "%s\n", kWheelOdomCsvHeader);
  while (auto e = src.next()) {
    if (const auto* t = std::get_if<TruthSample>(&*e)) {
      std::fprintf(gt.f, "%" PRId64, t->stamp_ns);
      put3(gt.f, t->p_BinW);
      std::fprintf(gt.f, ",%.17g,%.17g,%.17g,%.17g", t->q_BtoW.x(), t->q_BtoW.y(), t->q_BtoW.z(), t->q_BtoW.w());
      put3(gt.f, t->v_BinW);
      put3(gt.f, t->w_BinB);
      put3(gt.f, t->a_BinW);
      std::fputc('\n', gt.f);
    } else if (const auto* m = std::get_if<ImuSample>(&*e)) {
      std::fprintf(imu.f, "%" PRId64, m->stamp_ns);
      put3(imu.f, m->f_B);
      put3(imu.f, m->w_B);
      std::fputc('\n', imu.f);
    } else if (const auto* o = std::get_if<OdomSample>(&*e)) {
      std::fprintf(odom.f, "%" PRId64, o->stamp_ns);
      put3(odom.f, o->v_B);
      put3(odom.f, o->w_B);
      std::fprintf(odom.f, ",%.17g,%.17g\n", o->v_sigma_mps, o->w_sigma_radps);
    }
  }
  gt.close();
  imu.close();
  odom.close();
}

}  // namespace nr5g::sim
