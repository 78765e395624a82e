// Gentle field relief z = h(x, y): a sum of sinusoids with analytic gradient
// and Hessian (the robot's z, roll and pitch come from it).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "nr5g/robot_sim/config.hpp"

namespace nr5g::sim {

class Terrain {
 public:
  explicit Terrain(const WorldConfig& world);
  double height(double x, double y) const;
  Eigen::Vector2d gradient(double x, double y) const;
  Eigen::Matrix2d hessian(double x, double y) const;
  /// Upper bound of |grad h| over the plane (sum of amplitude * wavenumber).
  double max_slope() const;

 private:
  struct Wave {
    double amplitude_m;
    Eigen::Vector2d k;  ///< wave vector (rad/m)
    double phase_rad;
  };
  std::vector<Wave> waves_;
  double offset_m_ = 0.0;
};

}  // namespace nr5g::sim
