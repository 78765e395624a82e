// Internal: whole-file writes through NAME.part and a rename, like TumWriter,
// so a file that exists is complete.
#pragma once

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace nr5g::eval::detail {

inline void write_file_atomic(const std::string& path, const std::string& text) {
  const std::filesystem::path p(path);
  std::error_code ec;
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path(), ec);
  if (ec) throw std::runtime_error("cannot create directory " + p.parent_path().string() + ": " + ec.message());
  const std::string tmp = path + ".part";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp);
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot rename " + tmp + " to " + path + ": " + ec.message());
}

}  // namespace nr5g::eval::detail
