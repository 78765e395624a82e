#include "nr5g/factor_graph/so3_manifold.hpp"

#include "nr5g/nav/so3.hpp"

namespace nr5g::factor_graph {

namespace so3 = nav::so3;

Eigen::Matrix<double, 4, 3> quaternion_plus_jacobian(const Eigen::Quaterniond& q) {
  // q (x) (d/2, 1): vector part 1/2 (w I + [v]x) d, scalar part -1/2 v . d
  Eigen::Matrix<double, 4, 3> P;
  P.topRows<3>() = 0.5 * (q.w() * Eigen::Matrix3d::Identity() + so3::skew(q.vec()));
  P.row(3) = -0.5 * q.vec().transpose();
  return P;
}

bool So3Manifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  const Eigen::Map<const Eigen::Quaterniond> q(x);
  const Eigen::Map<const Eigen::Vector3d> d(delta);
  Eigen::Map<Eigen::Quaterniond> out(x_plus_delta);
  out = (q * so3::exp_q(d)).normalized();
  return true;
}

bool So3Manifold::PlusJacobian(const double* x, double* jacobian) const {
  const Eigen::Map<const Eigen::Quaterniond> q(x);
  Eigen::Map<Eigen::Matrix<double, 4, 3, Eigen::RowMajor>> J(jacobian);
  J = quaternion_plus_jacobian(q);
  return true;
}

bool So3Manifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  const Eigen::Map<const Eigen::Quaterniond> qy(y), qx(x);
  Eigen::Map<Eigen::Vector3d> out(y_minus_x);
  out = so3::log_q(qx.conjugate() * qy);
  return true;
}

bool So3Manifold::MinusJacobian(const double* x, double* jacobian) const {
  const Eigen::Map<const Eigen::Quaterniond> q(x);
  Eigen::Map<Eigen::Matrix<double, 3, 4, Eigen::RowMajor>> J(jacobian);
  J = 4.0 * quaternion_plus_jacobian(q).transpose();
  return true;
}

}  // namespace nr5g::factor_graph
