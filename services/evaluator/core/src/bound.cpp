#include "nr5g/evaluator/bound.hpp"

#include <cmath>
#include <stdexcept>

#include "numeric_csv.hpp"

namespace nr5g::eval {

std::vector<HebSample> read_heb(const std::string& bound_csv) {
  const auto csv = detail::read_numeric_csv(bound_csv);
  const int col_t = csv.column("stamp_s"), col_heb = csv.column("heb_m");
  if (col_t < 0 || col_heb < 0) throw std::runtime_error(bound_csv + ": header has no stamp_s / heb_m column");
  std::vector<HebSample> out;
  out.reserve(csv.rows.size());
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const double t = csv.rows[i][col_t];
    if (!std::isfinite(t)) throw std::runtime_error(bound_csv + ": data row " + std::to_string(i + 1) + ": no stamp_s");
    out.push_back({time::from_sec(t), csv.rows[i][col_heb]});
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
