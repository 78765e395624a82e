#include "nr5g/robot_sim/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace nr5g::sim {

namespace {
constexpr double kLaneOffsetM = 3.0;  // the return lanes through the barn: y = +3 and y = -3
}

PlanarPath make_field_path(const WorldConfig& w, const TrajectoryConfig& c) {
  // Right half (solar panels): rectangle inset 8 m east, 7 m north/south,
  // starting 10 m east of the barn; left half (open): inset 6 m west,
  // 5 m north/south, 8 m west of the barn. See docs/robot_sim.md.
  const double xr0 = w.barn_x_max_m + 10.0, xr1 = w.field_x_max_m - 8.0;
  const double yr_s = w.field_y_min_m + 7.0, yr_n = w.field_y_max_m - 7.0;
  const double xl0 = w.barn_x_min_m - 8.0, xl1 = w.field_x_min_m + 6.0;
  const double yl_s = w.field_y_min_m + 5.0, yl_n = w.field_y_max_m - 5.0;
  const double rr = c.right_corner_radius_m, rl = c.left_corner_radius_m;
  const double lc = c.transition_length_m;

  std::vector<PathCorner> v;
  auto corner = [&](double x, double y, double r) { v.push_back({{x, y}, r, lc}); };
  // Out of the barn eastwards on y = 0, then the right loop counter-clockwise:
  // south, east, north (weaving along the panel rows), west, south.
  corner(xr0, 0.0, rr);
  corner(xr0, yr_s, rr);
  corner(xr1, yr_s, rr);
  // Weave along the panel rows on the east edge (heading north), centred,
  // clear of the corner turns at both ends.
  const double edge = yr_n - yr_s;
  const double clear = rr + lc + 4.0;
  const int half_periods = static_cast<int>(std::floor((edge - 2.0 * clear) / c.weave_half_period_m));
  if (c.weave_amplitude_m > 0.0 && half_periods >= 2) {
    const double u0 = 0.5 * (edge - half_periods * c.weave_half_period_m);
    for (int j = 0; j <= half_periods; ++j) {
      const double off = (j == 0 || j == half_periods) ? 0.0 : (j % 2 == 1 ? -1.0 : 1.0) * c.weave_amplitude_m;
      v.push_back({{xr1 + off, yr_s + u0 + j * c.weave_half_period_m},
                   c.weave_radius_m,
                   std::min(lc, 0.2 * c.weave_half_period_m)});
    }
  }
  corner(xr1, yr_n, rr);
  corner(xr0, yr_n, rr);
  corner(xr0, kLaneOffsetM, rr);
  // West through the barn on y = +3 into the left half, then its loop:
  // north, west, south, east, north, and east through the barn on y = -3.
  corner(xl0, kLaneOffsetM, rl);
  corner(xl0, yl_n, rl);
  corner(xl1, yl_n, rl);
  corner(xl1, yl_s, rl);
  corner(xl0, yl_s, rl);
  corner(xl0, -kLaneOffsetM, rl);
  const Eigen::Vector2d end(w.barn_x_min_m / 6.0, -kLaneOffsetM);
  return PlanarPath(Eigen::Vector2d::Zero(), v, end);
}

namespace {

PlanarPath build_path(const RobotSimConfig& cfg) {
  try {
    return make_field_path(cfg.world, cfg.trajectory);
  } catch (const std::invalid_argument& e) {
    throw config::ConfigError(std::string("trajectory: the field path cannot be built with "
                                          "these radii/transitions/field size: ") +
                              e.what());
  }
}

}  // namespace

Trajectory::Trajectory(const RobotSimConfig& cfg)
    : path_(build_path(cfg)),
      terrain_(cfg.world),
      speed_(path_, cfg.trajectory.max_speed_mps, cfg.trajectory.max_accel_mps2, cfg.trajectory.max_lateral_accel_mps2,
             cfg.trajectory.start_still_s, cfg.trajectory.end_still_s) {
  const WorldConfig& w = cfg.world;
  const double m = cfg.trajectory.edge_margin_m;
  for (double s = 0.0; s <= path_.length_m(); s += 0.25) {
    const Eigen::Vector2d p = path_.at(s).p;
    if (p.x() < w.field_x_min_m + m || p.x() > w.field_x_max_m - m || p.y() < w.field_y_min_m + m ||
        p.y() > w.field_y_max_m - m) {
      std::ostringstream os;
      os << "trajectory.edge_margin_m: the path comes within " << m << " m of the field edge at (" << p.x() << ", "
         << p.y() << ") m; enlarge world.field_x_m/field_y_m or reduce the margin";
      throw config::ConfigError(os.str());
    }
  }
  duration_ns_ = time::from_sec(speed_.duration_s());

  // Split: first arc length with x < barn_x_min (scan, then bisection).
  double s_hi = -1.0;
  for (double s = 0.0; s <= path_.length_m(); s += 0.05)
    if (path_.at(s).p.x() < w.barn_x_min_m) {
      s_hi = s;
      break;
    }
  if (s_hi < 0.0) {
    split_ns_ = duration_ns_;
  } else {
    double s_lo = std::max(0.0, s_hi - 0.05);
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (s_lo + s_hi);
      (path_.at(mid).p.x() < w.barn_x_min_m ? s_hi : s_lo) = mid;
    }
    split_ns_ = static_cast<time::Ns>(std::ceil(speed_.time_at(s_hi) * 1e9));
  }
}

TruthSample Trajectory::at(time::Ns t) const {
  t = std::clamp<time::Ns>(t, 0, duration_ns_);
  const SpeedProfile::State st = speed_.at(time::to_sec(t));
  const PlanarPath::Point pt = path_.at(st.s);
  const Eigen::Vector2d tan(std::cos(pt.heading_rad), std::sin(pt.heading_rad));
  const Eigen::Vector2d nor(-tan.y(), tan.x());
  const double h = terrain_.height(pt.p.x(), pt.p.y());
  const Eigen::Vector2d g = terrain_.gradient(pt.p.x(), pt.p.y());
  const Eigen::Matrix2d hess = terrain_.hessian(pt.p.x(), pt.p.y());
  const double slope_t = g.dot(tan);
  const double tht = tan.dot(hess * tan);
  const double v2 = st.v * st.v;

  TruthSample out;
  out.stamp_ns = t;
  out.p_BinW = Eigen::Vector3d(pt.p.x(), pt.p.y(), h);
  out.v_BinW = st.v * Eigen::Vector3d(tan.x(), tan.y(), slope_t);
  // p_xy'' = s'' t + s'^2 kappa n;  z'' = grad h . p_xy'' + p_xy'^T H p_xy'.
  const Eigen::Vector2d a_xy = st.a * tan + v2 * pt.curvature_1pm * nor;
  out.a_BinW = Eigen::Vector3d(a_xy.x(), a_xy.y(), g.dot(a_xy) + v2 * tht);

  // Body axes: x along the 3D tangent (t, grad h . t), z the terrain normal
  // (-grad h, 1); they are orthogonal by construction. Their derivatives in s
  // give w_BinB = s' vee(R^T dR/ds) analytically.
  const Eigen::Vector3d ax(tan.x(), tan.y(), slope_t);
  const Eigen::Vector3d az(-g.x(), -g.y(), 1.0);
  const double nx = ax.norm(), nz = az.norm();
  const Eigen::Vector3d xb = ax / nx, zb = az / nz;
  const Eigen::Vector3d yb = zb.cross(xb);
  const Eigen::Vector3d dax(pt.curvature_1pm * nor.x(), pt.curvature_1pm * nor.y(),
                            tht + pt.curvature_1pm * g.dot(nor));
  const Eigen::Vector2d ht = hess * tan;
  const Eigen::Vector3d daz(-ht.x(), -ht.y(), 0.0);
  const Eigen::Vector3d dxb = (dax - xb * xb.dot(dax)) / nx;
  const Eigen::Vector3d dzb = (daz - zb * zb.dot(daz)) / nz;
  const Eigen::Vector3d dyb = dzb.cross(xb) + zb.cross(dxb);
  out.w_BinB = st.v * Eigen::Vector3d(zb.dot(dyb), xb.dot(dzb), yb.dot(dxb));

  Eigen::Matrix3d r;
  r.col(0) = xb;
  r.col(1) = yb;
  r.col(2) = zb;
  out.q_BtoW = Eigen::Quaterniond(r).normalized();
  return out;
}

}  // namespace nr5g::sim
