// RadioMap::save / load: a versioned little-endian binary file holding only
// the measured cells (docs/rem_mapper.md, "Map file").
//
//   "NR5GREM\0"  u32 version (1)
//   u32 len, fingerprint text (RemConfig::fingerprint)
//   f64 origin_x_m, origin_y_m, resolution_m; u32 width, height, tile_cells
//   u32 n_layers; per layer: u32 gnb_id, f64 x, y, z, tx_power_dbm, antenna_gain_dbi
//   per layer: u32 n_measured; n x (u32 cell_index, u32 count, f64 sum_residual_db)
//   u64 FNV-1a 64 of every preceding byte
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include "radio_map_impl.hpp"

namespace nr5g::rem_mapper {
namespace {

constexpr char kMagic[8] = {'N', 'R', '5', 'G', 'R', 'E', 'M', '\0'};
constexpr uint32_t kVersion = 1;

uint64_t fnv1a(const std::string& s, std::size_t n) {
  uint64_t h = 1469598103934665603ull;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(s[i]);
    h *= 1099511628211ull;
  }
  return h;
}

class Writer {
 public:
  template <typename T>
  void put(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    buf.append(b, sizeof(T));
  }
  std::string buf;
};

class Reader {
 public:
  explicit Reader(const std::string& s) : s_(s) {}
  template <typename T>
  bool get(T* v) {
    if (pos_ + sizeof(T) > s_.size()) return false;
    std::memcpy(v, s_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  bool bytes(std::size_t n, std::string* out) {
    if (pos_ + n > s_.size()) return false;
    out->assign(s_.data() + pos_, n);
    pos_ += n;
    return true;
  }
  std::size_t pos() const { return pos_; }

 private:
  const std::string& s_;
  std::size_t pos_ = 0;
};

std::string diff_fingerprint(const std::string& file, const std::string& mine) {
  // Both are "key=value;..." in the same key order: name what differs.
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string item;
    while (std::getline(ss, item, ';')) out.push_back(item);
    return out;
  };
  const auto a = split(file), b = split(mine);
  std::string d;
  for (std::size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
    const std::string x = i < a.size() ? a[i] : "(none)", y = i < b.size() ? b[i] : "(none)";
    if (x != y) d += (d.empty() ? "" : ", ") + std::string("file ") + x + " vs config " + y;
  }
  return d;
}

bool fail(std::string* error, const std::string& msg) {
  if (error) *error = msg;
  return false;
}

}  // namespace

bool RadioMap::save(const std::string& path, std::string* error) const {
  return write_map_file(path, serialize(), error);
}

std::string RadioMap::serialize() const {
  const Impl& m = *impl_;
  Writer w;
  w.buf.append(kMagic, sizeof kMagic);
  w.put(kVersion);
  const std::string fp = m.cfg.fingerprint();
  w.put(static_cast<uint32_t>(fp.size()));
  w.buf += fp;
  w.put(m.grid.origin_x_m);
  w.put(m.grid.origin_y_m);
  w.put(m.grid.resolution_m);
  w.put(m.grid.width);
  w.put(m.grid.height);
  w.put(m.grid.tile_cells);
  w.put(static_cast<uint32_t>(m.layers.size()));
  for (const Layer& l : m.layers) {
    w.put(l.cell.gnb_id);
    w.put(l.cell.p_GinW.x());
    w.put(l.cell.p_GinW.y());
    w.put(l.cell.p_GinW.z());
    w.put(l.cell.tx_power_dbm);
    w.put(l.cell.antenna_gain_dbi);
  }
  for (const Layer& l : m.layers) {
    w.put(static_cast<uint32_t>(l.measured.size()));
    for (const MeasuredCell& c : l.measured) {
      w.put(c.index);
      w.put(c.count);
      w.put(c.sum_residual_db);
    }
  }
  w.put(fnv1a(w.buf, w.buf.size()));
  return std::move(w.buf);
}

bool write_map_file(const std::string& path, const std::string& bytes, std::string* error) {
  // Atomic: path.part, fsync, rename, fsync the directory.
  const std::string part = path + ".part";
  const int fd = ::open(part.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return fail(error, "rem_mapper: cannot create " + part + ": " + std::strerror(errno));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string e = std::strerror(errno);
      ::close(fd);
      ::unlink(part.c_str());
      return fail(error, "rem_mapper: writing " + part + ": " + e);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string e = std::strerror(errno);
    ::unlink(part.c_str());
    return fail(error, "rem_mapper: syncing " + part + ": " + e);
  }
  if (::rename(part.c_str(), path.c_str()) != 0) {
    const std::string e = std::strerror(errno);
    ::unlink(part.c_str());
    return fail(error, "rem_mapper: renaming " + part + " to " + path + ": " + e);
  }
  const std::size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : path.substr(0, slash + 1);
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
  return true;
}

bool RadioMap::load(const std::string& path, std::string* error) {
  Impl& m = *impl_;
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(error, "rem_mapper: cannot open map file " + path);
  const std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string where = "rem_mapper: map file " + path + ": ";
  Reader r(s);
  std::string magic;
  if (!r.bytes(sizeof kMagic, &magic) || std::memcmp(magic.data(), kMagic, sizeof kMagic) != 0)
    return fail(error, where + "not a rem_mapper map (bad magic)");
  uint32_t version = 0;
  if (!r.get(&version)) return fail(error, where + "truncated (no version)");
  if (version != kVersion)
    return fail(error,
                where + "format version " + std::to_string(version) + ", this build reads " + std::to_string(kVersion));
  if (s.size() < r.pos() + sizeof(uint64_t)) return fail(error, where + "truncated");
  const std::size_t body = s.size() - sizeof(uint64_t);
  uint64_t stored = 0;
  std::memcpy(&stored, s.data() + body, sizeof stored);
  const bool checksum_ok = stored == fnv1a(s, body);

  auto truncated = [&](const char* what) {
    return fail(error, where + "truncated or corrupt (" + what + " at byte " + std::to_string(r.pos()) + " of " +
                           std::to_string(s.size()) + ")");
  };
  uint32_t fp_len = 0;
  std::string fp;
  if (!r.get(&fp_len) || fp_len > body || !r.bytes(fp_len, &fp)) return truncated("fingerprint");
  GridSpec g;
  uint32_t n_layers = 0;
  if (!r.get(&g.origin_x_m) || !r.get(&g.origin_y_m) || !r.get(&g.resolution_m) || !r.get(&g.width) ||
      !r.get(&g.height) || !r.get(&g.tile_cells) || !r.get(&n_layers))
    return truncated("grid header");
  if (!checksum_ok && r.pos() > body) return truncated("grid header");
  struct CellHdr {
    uint32_t id;
    double v[5];
  };
  std::vector<CellHdr> hdr(std::min<uint32_t>(n_layers, 4096));
  if (n_layers > 4096) return truncated("layer count");
  for (CellHdr& c : hdr) {
    if (!r.get(&c.id)) return truncated("cell header");
    for (double& v : c.v)
      if (!r.get(&v)) return truncated("cell header");
  }
  std::vector<std::vector<MeasuredCell>> cells(n_layers);
  const uint64_t n_cells = uint64_t{g.width} * g.height;
  for (auto& lc : cells) {
    uint32_t n = 0;
    if (!r.get(&n)) return truncated("layer cell count");
    if (uint64_t{n} * 16 > body) return truncated("layer cell count");
    lc.resize(n);
    for (MeasuredCell& c : lc)
      if (!r.get(&c.index) || !r.get(&c.count) || !r.get(&c.sum_residual_db)) return truncated("measured cell");
  }
  if (r.pos() != body) return truncated("end of data");
  if (!checksum_ok) return fail(error, where + "corrupt (checksum mismatch)");

  // Does the file belong to this map? Name what differs.
  std::ostringstream d;
  if (g.origin_x_m != m.grid.origin_x_m || g.origin_y_m != m.grid.origin_y_m || g.resolution_m != m.grid.resolution_m ||
      g.width != m.grid.width || g.height != m.grid.height || g.tile_cells != m.grid.tile_cells)
    d << "grid differs (file origin " << g.origin_x_m << ", " << g.origin_y_m << " m, resolution " << g.resolution_m
      << " m, " << g.width << " x " << g.height << " cells, tiles " << g.tile_cells << "; config origin "
      << m.grid.origin_x_m << ", " << m.grid.origin_y_m << " m, resolution " << m.grid.resolution_m << " m, "
      << m.grid.width << " x " << m.grid.height << " cells, tiles " << m.grid.tile_cells << "); ";
  if (n_layers != m.layers.size()) {
    d << "file has " << n_layers << " gNBs, config " << m.layers.size() << "; ";
  } else {
    for (std::size_t i = 0; i < m.layers.size(); ++i) {
      const radio::CellConfig& c = m.layers[i].cell;
      const double mine[5] = {c.p_GinW.x(), c.p_GinW.y(), c.p_GinW.z(), c.tx_power_dbm, c.antenna_gain_dbi};
      if (hdr[i].id != c.gnb_id) {
        d << "gNB " << i << " is id " << hdr[i].id << " in the file, " << c.gnb_id << " in the config; ";
        continue;
      }
      const char* names[5] = {"x", "y", "height", "tx_power_dbm", "antenna_gain_dbi"};
      for (int k = 0; k < 5; ++k)
        if (hdr[i].v[k] != mine[k])
          d << "gNB " << c.gnb_id << " " << names[k] << " " << hdr[i].v[k] << " in the file, " << mine[k]
            << " in the config; ";
    }
  }
  const std::string mine = m.cfg.fingerprint();
  if (fp != mine) d << "config differs: " << diff_fingerprint(fp, mine) << "; ";
  if (!d.str().empty()) return fail(error, where + "does not belong to this map, refused: " + d.str());
  for (const auto& lc : cells) {
    std::vector<uint8_t> seen(static_cast<std::size_t>(n_cells), 0);
    for (const MeasuredCell& c : lc) {
      if (c.index >= n_cells || c.count == 0 || !std::isfinite(c.sum_residual_db) || seen[c.index])
        return fail(error, where + "corrupt (invalid measured cell " + std::to_string(c.index) + ")");
      seen[c.index] = 1;
    }
  }

  m.reset_layers();
  for (std::size_t i = 0; i < m.layers.size(); ++i)
    for (const MeasuredCell& c : cells[i]) m.add_to_cell(m.layers[i], c.index, c.count, c.sum_residual_db);
  ++m.version;
  return true;
}

}  // namespace nr5g::rem_mapper
