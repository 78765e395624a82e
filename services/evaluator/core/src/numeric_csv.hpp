// Internal: a numeric CSV with a header line (bound.csv, pcrb.csv). Cells
// parse with strtod ("nan" and empty cells are NaN). Errors name the file.
#pragma once

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace nr5g::eval::detail {

struct NumericCsv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;  // each padded with NaN to header.size()
  /// Index of `name` in the header, or -1.
  int column(const std::string& name) const {
    for (std::size_t c = 0; c < header.size(); ++c)
      if (header[c] == name) return static_cast<int>(c);
    return -1;
  }
};

inline NumericCsv read_numeric_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  NumericCsv csv;
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty (expected a header line)");
  {
    std::istringstream is(line);
    std::string cell;
    while (std::getline(is, cell, ',')) csv.header.push_back(cell);
  }
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<double> row(csv.header.size(), std::nan(""));
    std::istringstream is(line);
    std::string cell;
    for (std::size_t c = 0; std::getline(is, cell, ',') && c < row.size(); ++c)
      if (!cell.empty()) row[c] = std::strtod(cell.c_str(), nullptr);
    csv.rows.push_back(std::move(row));
  }
  return csv;
}

}  // namespace nr5g::eval::detail
