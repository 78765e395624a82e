// The planar path: a polyline of corners, each rounded by a symmetric
// clothoid-arc-clothoid turn, so curvature is continuous and piecewise linear
// in arc length (lateral acceleration is continuous at constant speed).
//
// Heading is integrated exactly (quadratic in arc length within a piece);
// x, y come from a table at <= 0.25 m plus 5-point Gauss-Legendre from the
// nearest node (error ~1e-13 m).
#pragma once

#include <vector>

#include <Eigen/Core>

namespace nr5g::sim {

struct PathCorner {
  Eigen::Vector2d p;           ///< the polyline vertex (the turn cuts inside it)
  double radius_m;             ///< arc radius
  double transition_length_m;  ///< clothoid length each side (shortened if the turn is small)
};

class PlanarPath {
 public:
  struct Point {
    Eigen::Vector2d p;
    double heading_rad;    ///< of the tangent, from +x towards +y
    double curvature_1pm;  ///< signed, > 0 turning left
  };

  /// Throws std::invalid_argument when two turns overlap (a straight would be
  /// negative) or a corner is degenerate.
  PlanarPath(const Eigen::Vector2d& start, const std::vector<PathCorner>& corners, const Eigen::Vector2d& end);

  double length_m() const { return length_m_; }
  /// s is clamped to [0, length].
  Point at(double s) const;
  double curvature(double s) const;

 private:
  struct Piece {
    double s0, length, psi0, kappa0, dkappa;  ///< kappa(u) = kappa0 + dkappa u
    std::size_t node0;                        ///< first table node
    std::size_t nodes;
    double node_step;
  };
  void add_piece(double length, double kappa0, double kappa1);
  std::size_t piece_index(double s) const;

  std::vector<Piece> pieces_;
  std::vector<Eigen::Vector2d> nodes_;  ///< position at piece.s0 + j * node_step
  Eigen::Vector2d start_;
  double length_m_ = 0.0;
};

}  // namespace nr5g::sim
