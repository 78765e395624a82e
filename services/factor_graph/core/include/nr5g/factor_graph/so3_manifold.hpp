// SO(3) as a ceres::Manifold on a unit quaternion (Eigen storage x, y, z, w)
// with the right (body-frame) perturbation used everywhere in the estimators:
//   Plus(q, d)  = q (x) Exp(d),   Minus(y, x) = Log(x^-1 (x) y).
// Minus is exactly what the marginalisation prior evaluates (Minus(x, x0)).
#pragma once

#include <ceres/manifold.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace nr5g::factor_graph {

class So3Manifold final : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 4; }
  int TangentSize() const override { return 3; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;
};

/// d(q (x) Exp(d))/dd at d = 0, 4 x 3 (rows x, y, z, w).
Eigen::Matrix<double, 4, 3> quaternion_plus_jacobian(const Eigen::Quaterniond& q);

/// For an analytic cost function: given the Jacobian in the tangent space
/// (rows x 3) returns the ambient one (rows x 4) that Ceres multiplies by
/// PlusJacobian: J_amb = 4 J_tan P^T, since P^T P = I/4 for a unit q.
template <int Rows>
Eigen::Matrix<double, Rows, 4> tangent_to_ambient(const Eigen::Matrix<double, Rows, 3>& J_tan,
                                                  const Eigen::Quaterniond& q) {
  return 4.0 * J_tan * quaternion_plus_jacobian(q).transpose();
}

}  // namespace nr5g::factor_graph
