// TUM trajectory files: one line per pose, `stamp x y z qx qy qz qw`, stamp
// in seconds of scenario time (docs/conventions.md). Written through a
// temporary file and renamed on close, so a file that exists is complete.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "nr5g/common/time.hpp"

namespace nr5g::eval {

struct TumPose {
  time::Ns stamp_ns;
  Eigen::Vector3d p;
  Eigen::Quaterniond q;
};

class TumWriter {
 public:
  /// Creates parent directories; throws std::runtime_error naming the path.
  explicit TumWriter(std::string path);
  ~TumWriter();
  TumWriter(const TumWriter&) = delete;
  TumWriter& operator=(const TumWriter&) = delete;

  void write(const TumPose& pose);
  /// Flushes, closes and renames into place; idempotent.
  void close();
  std::size_t count() const { return count_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string tmp_path_;
  std::FILE* file_ = nullptr;
  std::size_t count_ = 0;
};

/// Reads a TUM file; throws std::runtime_error naming the file and line.
std::vector<TumPose> read_tum(const std::string& path);

}  // namespace nr5g::eval
