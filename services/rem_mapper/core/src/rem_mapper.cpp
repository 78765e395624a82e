// RemMapper: the BEB around the map (paper sec. 3.4).
#include "nr5g/rem_mapper/rem_mapper.hpp"

#include <algorithm>
#include <cmath>

namespace nr5g::rem_mapper {

RemMapper::RemMapper(const RemConfig& cfg, const radio::RadioConfig& radio, const std::vector<radio::CellConfig>& cells,
                     const nav::EkfConfig& ekf, Eigen::Vector3d p_AinB, uint64_t seed)
    : cfg_(cfg), map_(cfg, radio, cells), ekf_(ekf), p_AinB_(std::move(p_AinB)), rng_(seed) {}

void RemMapper::add_localization(time::Ns stamp, const Eigen::Vector3d& p_BinW, const Eigen::Quaterniond& q_BtoW) {
  if (!p_BinW.allFinite() || !q_BtoW.coeffs().allFinite() || q_BtoW.norm() < 0.5) return;
  if (!poses_.empty() && stamp <= poses_.back().stamp_ns) return;  // out of order: dropped
  poses_.push_back({stamp, p_BinW, q_BtoW.normalized()});
  const time::Ns keep = time::from_sec(cfg_.pose_buffer_s);
  while (poses_.size() > 2 && poses_.front().stamp_ns < stamp - keep) poses_.pop_front();
}

void RemMapper::add_imu(const nav::ImuSample& imu) {
  if (cfg_.profile == Profile::Paper) ekf_.process_imu(imu);
}
void RemMapper::add_odom(const nav::OdomSample& odom) {
  if (cfg_.profile == Profile::Paper) ekf_.process_odom(odom);
}

bool RemMapper::pose_at(time::Ns t, Pose* out) const {
  if (poses_.empty()) return false;
  const time::Ns gap = time::from_sec(cfg_.max_pose_gap_s);
  if (t < poses_.front().stamp_ns) return false;  // before the first: a later one may or may not be in yet
  if (t == poses_.front().stamp_ns) {
    *out = poses_.front();
    return true;
  }
  if (t >= poses_.back().stamp_ns) {
    // The matching localization has not arrived yet: the latest one, if
    // recent enough (no extrapolation).
    if (t - poses_.back().stamp_ns > gap) return false;
    *out = poses_.back();
    return true;
  }
  const auto it =
      std::lower_bound(poses_.begin(), poses_.end(), t, [](const Pose& p, time::Ns s) { return p.stamp_ns < s; });
  const Pose& b = *it;
  const Pose& a = *(it - 1);
  if (b.stamp_ns - a.stamp_ns > 2 * gap) {  // a hole in the localization stream: the nearer end
    const Pose& nearer = (t - a.stamp_ns <= b.stamp_ns - t) ? a : b;
    if (std::llabs(nearer.stamp_ns - t) > gap) return false;
    *out = nearer;
    return true;
  }
  const double u = static_cast<double>(t - a.stamp_ns) / static_cast<double>(b.stamp_ns - a.stamp_ns);
  out->stamp_ns = t;
  out->p_BinW = (1.0 - u) * a.p_BinW + u * b.p_BinW;
  out->q_BtoW = a.q_BtoW.slerp(u, b.q_BtoW);
  return true;
}

std::optional<RssiFix> RemMapper::add_epoch(const RssiEpoch& e) {
  Pose pose;
  if (!pose_at(e.stamp_ns, &pose)) {
    ++counters_.no_pose;
    return std::nullopt;
  }
  const Eigen::Vector3d lever_W = pose.q_BtoW * p_AinB_;
  const Eigen::Vector3d p_AinW = pose.p_BinW + lever_W;

  // Solve first, on the map as it was before this epoch (no self-fit).
  std::optional<RssiFix> out;
  bool due = cfg_.profile == Profile::Default;
  if (!due) {
    const time::Ns period = time::from_sec(1.0 / cfg_.rssi_pose_hz);
    if (!solved_once_ || e.stamp_ns >= last_solve_ns_) {
      due = true;
      // Next due time on a fixed schedule (mean rate = rssi_pose_hz); restart
      // it after a gap.
      last_solve_ns_ =
          (!solved_once_ || e.stamp_ns - last_solve_ns_ > period) ? e.stamp_ns + period : last_solve_ns_ + period;
      solved_once_ = true;
    }
  }
  if (due) {
    const Solution2d sol = cfg_.profile == Profile::Paper ? solve_ga(map_, e.rss, p_AinW.head<2>(), cfg_, rng_)
                                                          : solve_disc(map_, e.rss, p_AinW.head<2>(), cfg_);
    if (!sol.ok) {
      ++counters_.solve_failures;
    } else {
      ++counters_.solves;
      RssiFix fix;
      fix.ok = true;
      fix.stamp_ns = e.stamp_ns;
      fix.fitness_db = sol.fitness_db;
      fix.n_gnbs = sol.n_gnbs;
      // The solver locates the antenna in 2D; the base is the antenna minus
      // the lever arm rotated by the FEB attitude, z is the FEB's.
      fix.p_BinW = Eigen::Vector3d(sol.p_AinW.x() - lever_W.x(), sol.p_AinW.y() - lever_W.y(), pose.p_BinW.z());
      fix.cov.setZero();
      fix.cov.topLeftCorner<2, 2>() = sol.cov;
      fix.cov(2, 2) = cfg_.z_variance_m2;
      if (cfg_.profile == Profile::Paper) {
        // The paper's smoothing EKF (UEB configuration): IMU + odometry + the GA fix.
        nav::PositionFix pf;
        pf.stamp_ns = e.stamp_ns;
        pf.p_inW = Eigen::Vector3d(sol.p_AinW.x(), sol.p_AinW.y(), p_AinW.z());
        pf.cov = fix.cov;
        pf.point = nav::FixPoint::Antenna;
        pf.planar = true;
        ekf_.process_fix(pf);
        if (ekf_.initialised()) {
          // The filter at the epoch, not at its latest IMU sample (up to the
          // replay window later when the solve is behind).
          const nav::PoseWithCov s = ekf_.state_at(e.stamp_ns);
          if (s.valid && s.p_BinW.allFinite()) {
            fix.p_BinW = s.p_BinW;
            fix.cov = s.cov_p_theta.topLeftCorner<3, 3>();
          }
        }
      }
      out = fix;
    }
  }

  for (const RssiSample& s : e.rss) map_.add(s.gnb_id, p_AinW, s.rssi_dbm);
  return out;
}

RadioMap& RemMapper::map() { return map_; }
const RadioMap& RemMapper::map() const { return map_; }

const Counters& RemMapper::counters() const {
  const Counters& m = map_.counters();
  counters_.accepted = m.accepted;
  counters_.not_finite = m.not_finite;
  counters_.out_of_range = m.out_of_range;
  counters_.unknown_gnb = m.unknown_gnb;
  counters_.outside_area = m.outside_area;
  return counters_;
}

}  // namespace nr5g::rem_mapper
