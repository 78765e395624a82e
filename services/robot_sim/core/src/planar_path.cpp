#include "nr5g/robot_sim/planar_path.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace nr5g::sim {
namespace {

constexpr double kNodeStepM = 0.25;

// Integral of (cos psi(u), sin psi(u)) over [a, b], psi(u) = psi0 + k0 u + dk u^2 / 2,
// by 5-point Gauss-Legendre (psi is a quadratic: on <= 0.25 m the error is ~1e-15 m).
Eigen::Vector2d integrate_tangent(double psi0, double k0, double dk, double a, double b) {
  static constexpr double kX[5] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640,
                                   0.9061798459386640};
  static constexpr double kW[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665, 0.2369268850561891,
                                   0.2369268850561891};
  const double half = 0.5 * (b - a);
  const double mid = 0.5 * (a + b);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (int i = 0; i < 5; ++i) {
    const double u = mid + half * kX[i];
    const double psi = psi0 + k0 * u + 0.5 * dk * u * u;
    sum += kW[i] * Eigen::Vector2d(std::cos(psi), std::sin(psi));
  }
  return half * sum;
}

// Same over a long interval, subdivided.
Eigen::Vector2d integrate_long(double psi0, double k0, double dk, double length) {
  const int n = std::max(1, static_cast<int>(std::ceil(length / kNodeStepM)));
  Eigen::Vector2d d = Eigen::Vector2d::Zero();
  for (int j = 0; j < n; ++j) d += integrate_tangent(psi0, k0, dk, length * j / n, length * (j + 1) / n);
  return d;
}

struct Turn {
  double delta = 0.0;  // signed deflection (rad), > 0 left
  double radius = 0.0;
  double transition = 0.0;  // effective clothoid length
  double arc_length = 0.0;
  double tangent = 0.0;  // distance from the vertex to the turn's start and end
};

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

}  // namespace

PlanarPath::PlanarPath(const Eigen::Vector2d& start, const std::vector<PathCorner>& corners, const Eigen::Vector2d& end)
    : start_(start) {
  std::vector<Eigen::Vector2d> pts{start};
  for (const PathCorner& c : corners) pts.push_back(c.p);
  pts.push_back(end);
  std::vector<double> heading;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const Eigen::Vector2d d = pts[i + 1] - pts[i];
    if (d.norm() < 1e-9)
      throw std::invalid_argument("path: two consecutive points coincide at index " + std::to_string(i));
    heading.push_back(std::atan2(d.y(), d.x()));
  }

  // Symmetric clothoid-arc-clothoid turn at each corner; its tangent length T
  // follows from the end point (ex, ey) of the turn integrated from heading 0:
  // ex = T (1 + cos delta).
  std::vector<Turn> turns(corners.size());
  for (std::size_t i = 0; i < corners.size(); ++i) {
    Turn& t = turns[i];
    t.delta = wrap(heading[i + 1] - heading[i]);
    if (std::abs(t.delta) < 1e-9) continue;  // collinear: no turn
    if (std::abs(t.delta) > M_PI - 1e-3)
      throw std::invalid_argument("path: corner " + std::to_string(i) + " turns back on itself");
    const double sgn = t.delta > 0 ? 1.0 : -1.0;
    t.radius = corners[i].radius_m;
    t.transition = std::min(corners[i].transition_length_m, std::abs(t.delta) * t.radius);
    t.arc_length = t.radius * (std::abs(t.delta) - t.transition / t.radius);
    const double k = sgn / t.radius;
    Eigen::Vector2d e = Eigen::Vector2d::Zero();
    double psi = 0.0;
    if (t.transition > 0) {
      e += integrate_long(psi, 0.0, k / t.transition, t.transition);
      psi += 0.5 * k * t.transition;
    }
    if (t.arc_length > 0) {
      e += integrate_long(psi, k, 0.0, t.arc_length);
      psi += k * t.arc_length;
    }
    if (t.transition > 0) {
      e += integrate_long(psi, k, -k / t.transition, t.transition);
    }
    t.tangent = e.x() / (1.0 + std::cos(t.delta));
  }

  double psi = heading.front();
  auto add = [&](double length, double k0, double k1) {
    if (length <= 1e-12) return;
    Piece p{};
    p.s0 = length_m_;
    p.length = length;
    p.psi0 = psi;
    p.kappa0 = k0;
    p.dkappa = (k1 - k0) / length;
    p.node0 = nodes_.size();
    p.nodes = static_cast<std::size_t>(std::max(1.0, std::ceil(length / kNodeStepM)));
    p.node_step = length / static_cast<double>(p.nodes);
    Eigen::Vector2d pos = nodes_.empty() ? start_ : nodes_.back();
    // Nodes: the first repeats the previous piece's end (positions are continuous).
    nodes_.push_back(pos);
    for (std::size_t j = 0; j < p.nodes; ++j) {
      pos += integrate_tangent(psi, k0, p.dkappa, p.node_step * static_cast<double>(j),
                               p.node_step * static_cast<double>(j + 1));
      nodes_.push_back(pos);
    }
    psi += k0 * length + 0.5 * p.dkappa * length * length;
    length_m_ += length;
    pieces_.push_back(p);
  };

  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const double t_in = i > 0 ? turns[i - 1].tangent : 0.0;
    const double t_out = i < turns.size() ? turns[i].tangent : 0.0;
    const double straight = (pts[i + 1] - pts[i]).norm() - t_in - t_out;
    if (straight < -1e-9)
      throw std::invalid_argument("path: the turns at points " + std::to_string(i) + " and " + std::to_string(i + 1) +
                                  " overlap by " + std::to_string(-straight) + " m (reduce radii or transitions)");
    add(std::max(0.0, straight), 0.0, 0.0);
    if (i < turns.size() && turns[i].tangent > 0) {
      const Turn& t = turns[i];
      const double k = (t.delta > 0 ? 1.0 : -1.0) / t.radius;
      add(t.transition, 0.0, k);
      add(t.arc_length, k, k);
      add(t.transition, k, 0.0);
    }
  }
  if (pieces_.empty()) throw std::invalid_argument("path: empty");
}

std::size_t PlanarPath::piece_index(double s) const {
  auto it = std::upper_bound(pieces_.begin(), pieces_.end(), s, [](double v, const Piece& p) { return v < p.s0; });
  return it == pieces_.begin() ? 0 : static_cast<std::size_t>(it - pieces_.begin()) - 1;
}

PlanarPath::Point PlanarPath::at(double s) const {
  s = std::clamp(s, 0.0, length_m_);
  const Piece& p = pieces_[piece_index(s)];
  const double u = std::min(s - p.s0, p.length);
  const std::size_t j = std::min(static_cast<std::size_t>(u / p.node_step), p.nodes - 1);
  const double uj = p.node_step * static_cast<double>(j);
  Point out;
  out.p = nodes_[p.node0 + j] + integrate_tangent(p.psi0, p.kappa0, p.dkappa, uj, u);
  out.heading_rad = p.psi0 + p.kappa0 * u + 0.5 * p.dkappa * u * u;
  out.curvature_1pm = p.kappa0 + p.dkappa * u;
  return out;
}

double PlanarPath::curvature(double s) const {
  s = std::clamp(s, 0.0, length_m_);
  const Piece& p = pieces_[piece_index(s)];
  return p.kappa0 + p.dkappa * std::min(s - p.s0, p.length);
}

}  // namespace nr5g::sim
