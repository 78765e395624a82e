#include "nr5g/evaluator/bound.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace nr5g::eval {

std::vector<HebSample> read_heb(const std::string& bound_csv) {
  std::ifstream in(bound_csv);
  if (!in) throw std::runtime_error("cannot open " + bound_csv);
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(bound_csv + ": empty (expected a header line)");
  int col_t = -1, col_heb = -1;
  {
    std::istringstream is(line);
    std::string cell;
    for (int c = 0; std::getline(is, cell, ','); ++c) {
      if (cell == "stamp_s") col_t = c;
      if (cell == "heb_m") col_heb = c;
    }
  }
  if (col_t < 0 || col_heb < 0) throw std::runtime_error(bound_csv + ": header has no stamp_s / heb_m column");
  std::vector<HebSample> out;
  std::size_t n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    std::istringstream is(line);
    std::string cell;
    double t = std::nan(""), heb = std::nan("");
    for (int c = 0; std::getline(is, cell, ','); ++c) {
      // strtod reads "nan" as NaN; an empty cell stays NaN.
      if (c == col_t) t = std::strtod(cell.c_str(), nullptr);
      if (c == col_heb) heb = cell.empty() ? std::nan("") : std::strtod(cell.c_str(), nullptr);
    }
    if (!std::isfinite(t)) throw std::runtime_error(bound_csv + ":" + std::to_string(n) + ": no stamp_s");
    out.push_back({time::from_sec(t), heb});
  }
  return out;
}

BoundStats heb_rms(const std::vector<HebSample>& heb, time::Ns t_from, time::Ns t_to) {
  BoundStats b;
  double sum2 = 0.0;
  for (const auto& h : heb)
    if (h.stamp_ns >= t_from && h.stamp_ns <= t_to && std::isfinite(h.heb_m)) {
      sum2 += h.heb_m * h.heb_m;
      ++b.epochs;
    }
  b.heb_rms_m = b.epochs ? std::sqrt(sum2 / static_cast<double>(b.epochs)) : std::nan("");
  return b;
}

}  // namespace nr5g::eval
