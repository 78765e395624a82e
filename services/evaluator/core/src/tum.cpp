#include "nr5g/evaluator/tum.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace nr5g::eval {

TumWriter::TumWriter(std::string path) : path_(std::move(path)), tmp_path_(path_ + ".part") {
  const std::filesystem::path p(path_);
  std::error_code ec;
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path(), ec);
  if (ec) throw std::runtime_error("cannot create directory " + p.parent_path().string() + ": " + ec.message());
  file_ = std::fopen(tmp_path_.c_str(), "w");
  if (!file_) throw std::runtime_error("cannot write " + tmp_path_ + ": " + std::strerror(errno));
}

TumWriter::~TumWriter() {
  try {
    close();
  } catch (...) {
  }
}

void TumWriter::write(const TumPose& pose) {
  const Eigen::Quaterniond q = pose.q.normalized();
  // Stamp with ns resolution, positions to 0.1 mm.
  std::fprintf(file_, "%.9f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", time::to_sec(pose.stamp_ns), pose.p.x(), pose.p.y(),
               pose.p.z(), q.x(), q.y(), q.z(), q.w());
  ++count_;
}

void TumWriter::close() {
  if (!file_) return;
  const bool ok = std::fflush(file_) == 0;
  std::fclose(file_);
  file_ = nullptr;
  if (!ok) throw std::runtime_error("write failed for " + tmp_path_);
  std::filesystem::rename(tmp_path_, path_);
}

std::vector<TumPose> read_tum(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::vector<TumPose> out;
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    // strtod, not >>: a diverged estimator's "nan" / "-nan" / "inf" position is read (and
    // scored as beyond any bound, health.hpp), not an error that stops the whole report.
    double v[8];
    const char* c = line.c_str();
    for (double& x : v) {
      char* end = nullptr;
      x = std::strtod(c, &end);
      if (end == c)
        throw std::runtime_error(path + ":" + std::to_string(n) + ": expected 8 numbers (stamp x y z qx qy qz qw)");
      c = end;
    }
    if (!std::isfinite(v[0])) throw std::runtime_error(path + ":" + std::to_string(n) + ": the stamp is not finite");
    out.push_back(
        {time::from_sec(v[0]), Eigen::Vector3d(v[1], v[2], v[3]), Eigen::Quaterniond(v[7], v[4], v[5], v[6])});
  }
  return out;
}

}  // namespace nr5g::eval
