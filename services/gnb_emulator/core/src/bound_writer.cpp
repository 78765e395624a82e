#include "nr5g/gnb_emulator/bound_writer.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace nr5g::gnb_emulator {

BoundWriter::BoundWriter(const std::string& path, const std::vector<radio::CellConfig>& cells)
    : path_(path), cells_(cells) {
  const std::filesystem::path p(path);
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
  f_ = std::fopen((path + ".part").c_str(), "w");
  if (!f_) throw std::runtime_error("cannot write " + path + ".part");
  std::fprintf(f_, "stamp_s,epoch,n_gnbs,peb_m,heb_m");
  for (const auto& c : cells_) std::fprintf(f_, ",crlb_m_gnb%u", c.gnb_id);
  for (const auto& c : cells_) std::fprintf(f_, ",snr_out_db_gnb%u", c.gnb_id);
  for (const auto& c : cells_) std::fprintf(f_, ",nlos_gnb%u", c.gnb_id);
  std::fprintf(f_, "\n");
}

BoundWriter::~BoundWriter() {
  try {
    close();
  } catch (...) {
  }
}

void BoundWriter::write(const EpochBound& b) {
  std::fprintf(f_, "%.9f,%lld,%zu,%.6g,%.6g", 1e-9 * static_cast<double>(b.stamp_ns),
               static_cast<long long>(b.epoch_index), b.gnb_ids.size(), b.observable ? b.peb_m : std::nan(""),
               b.observable ? b.heb_m : std::nan(""));
  for (int pass = 0; pass < 3; ++pass)
    for (const auto& c : cells_) {
      double v = std::nan("");
      for (std::size_t i = 0; i < b.gnb_ids.size(); ++i)
        if (b.gnb_ids[i] == c.gnb_id)
          v = pass == 0   ? b.range_crlb_m[i]
              : pass == 1 ? b.snr_out_db[i]
                          : (i < b.nlos_random.size() && b.nlos_random[i] ? 1.0 : 0.0);
      std::fprintf(f_, ",%.6g", v);
    }
  std::fprintf(f_, "\n");
}

void BoundWriter::close() {
  if (!f_) return;
  std::fclose(f_);
  f_ = nullptr;
  std::filesystem::rename(path_ + ".part", path_);
}

}  // namespace nr5g::gnb_emulator
