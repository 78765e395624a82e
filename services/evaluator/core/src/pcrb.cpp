#include "nr5g/evaluator/pcrb.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>

#include "nr5g/nav/measurement_models.hpp"
#include "nr5g/nav/nav_state.hpp"
#include "nr5g/nav/so3.hpp"
#include "nr5g/robot_sim/trajectory.hpp"
#include "numeric_csv.hpp"
#include "write_file.hpp"

namespace nr5g::eval {

namespace pf = nav;

std::vector<RangeBoundEpoch> read_range_bounds(const std::string& bound_csv) {
  const auto csv = detail::read_numeric_csv(bound_csv);
  const int col_t = csv.column("stamp_s");
  if (col_t < 0) throw std::runtime_error(bound_csv + ": header has no stamp_s column");
  const std::string prefix = "crlb_m_gnb";
  std::vector<std::pair<int, uint32_t>> cols;  // (column, gNB id)
  for (std::size_t c = 0; c < csv.header.size(); ++c) {
    const std::string& h = csv.header[c];
    if (h.rfind(prefix, 0) != 0 || h.size() == prefix.size()) continue;
    char* end = nullptr;
    const unsigned long id = std::strtoul(h.c_str() + prefix.size(), &end, 10);
    if (end == nullptr || *end != '\0') throw std::runtime_error(bound_csv + ": bad column name '" + h + "'");
    cols.emplace_back(static_cast<int>(c), static_cast<uint32_t>(id));
  }
  if (cols.empty()) throw std::runtime_error(bound_csv + ": header has no crlb_m_gnb<ID> column");
  std::vector<std::pair<int, uint32_t>> nlos_cols;
  for (const auto& [c, id] : cols) {
    const int k = csv.column("nlos_gnb" + std::to_string(id));
    if (k >= 0) nlos_cols.emplace_back(k, id);
  }
  std::vector<RangeBoundEpoch> out;
  out.reserve(csv.rows.size());
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const auto& row = csv.rows[i];
    if (!std::isfinite(row[col_t]))
      throw std::runtime_error(bound_csv + ": data row " + std::to_string(i + 1) + ": no stamp_s");
    RangeBoundEpoch e;
    e.stamp_ns = time::from_sec(row[col_t]);
    for (const auto& [c, id] : cols)
      if (std::isfinite(row[c]) && row[c] > 0.0) e.sigma_m.emplace_back(id, row[c]);
    for (const auto& [c, id] : nlos_cols)
      if (row[c] == 1.0) e.nlos_ids.push_back(id);
    out.push_back(std::move(e));
  }
  return out;
}

double nlos_shift_sigma(double mu_lg, double sigma_lg) {
  const double sg = sigma_lg * std::log(10.0), mu = mu_lg * std::log(10.0);
  if (sg <= 0.0) return 0.0;  // a known excess: no information lost
  return std::exp(mu - sg * sg) / std::sqrt(1.0 + 1.0 / (sg * sg));
}

std::vector<PcrbSample> radio_inertial_pcrb(const PcrbModel& model, const std::vector<RangeBoundEpoch>& epochs) {
  const sim::Trajectory traj(model.sim);
  const time::Ns end = model.end_ns > 0 ? std::min(model.end_ns, traj.duration_ns()) : traj.duration_ns();
  const time::Ns period = model.sim.imu.period_ns();
  const double dt = time::to_sec(period);
  pf::ImuNoise noise;
  noise.accelerometer_noise_density = model.sim.imu.accelerometer_noise_density;
  noise.gyroscope_noise_density = model.sim.imu.gyroscope_noise_density;
  noise.accelerometer_random_walk = model.sim.imu.accelerometer_random_walk;
  noise.gyroscope_random_walk = model.sim.imu.gyroscope_random_walk;
  const Eigen::Matrix<double, 15, 15> Q = pf::process_noise(dt, noise);

  // The nuisance states after the 15 navigation ones, each block only when
  // the scenario has that error: per gNB [static, drift] (sync, Tx TEG);
  // the UE clock [x, f] and the common constant; per gNB 3 survey axes;
  // per gNB the NLoS excess.
  std::map<uint32_t, int> index;
  for (const auto& [id, p] : model.gnb) index.emplace(id, static_cast<int>(index.size()));
  const int ng = static_cast<int>(index.size());
  const bool sync = model.sync_static_sigma_m > 0.0 || model.sync_drift_sigma_m > 0.0;
  const bool clock = model.clock_p0.trace() > 0.0;
  const bool common = model.common_static_sigma_m > 0.0;
  const bool survey = model.survey_horizontal_sigma_m > 0.0 || model.survey_vertical_sigma_m > 0.0;
  const bool nlos = model.nlos_excess_sigma_m > 0.0;
  int n = 15;
  auto take = [&n](bool on, int k) {
    const int at = n;
    if (on) n += k;
    return at;
  };
  const int i_sync = take(sync, 2 * ng), i_clock = take(clock, 2), i_common = take(common, 1),
            i_survey = take(survey, 3 * ng), i_nlos = take(nlos, ng);
  const int m = n - 15;
  auto s_static = [&](int g) { return i_sync + 2 * g; };
  auto s_drift = [&](int g) { return i_sync + 2 * g + 1; };
  const double phi = sync ? std::exp(-dt / model.sync_drift_tau_s) : 1.0;
  const double q_drift = model.sync_drift_sigma_m * model.sync_drift_sigma_m * (1.0 - phi * phi);
  const double s_nlos2 = model.nlos_excess_sigma_m * model.nlos_excess_sigma_m;
  // Per-step transition of the nuisance states, A = diag(d) except the
  // clock's 2x2 block: offsets and survey constant, drifts decay by phi, the
  // NLoS excess by its correlation over the step's path length.
  Eigen::VectorXd d = Eigen::VectorXd::Ones(m);
  if (sync)
    for (int g = 0; g < ng; ++g) d(s_drift(g) - 15) = phi;
  auto A_left = [&](auto&& M) {  // M <- A M (M has m rows)
    M = d.asDiagonal() * M;
    if (clock) M.middleRows(i_clock - 15, 2) = (model.clock_phi * M.middleRows(i_clock - 15, 2)).eval();
  };
  auto A_right = [&](auto&& M) {  // M <- M A^T (M has m columns)
    M = M * d.asDiagonal();
    if (clock) M.middleCols(i_clock - 15, 2) = (M.middleCols(i_clock - 15, 2) * model.clock_phi.transpose()).eval();
  };

  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n, n);
  P.block<3, 3>(pf::kTh, pf::kTh)
      .diagonal()
      .setConstant(model.prior_attitude_sigma_rad * model.prior_attitude_sigma_rad);
  P.block<3, 3>(pf::kP, pf::kP).diagonal().setConstant(model.prior_position_sigma_m * model.prior_position_sigma_m);
  P.block<3, 3>(pf::kV, pf::kV).diagonal().setConstant(model.prior_velocity_sigma_mps * model.prior_velocity_sigma_mps);
  const double sbg = model.sim.imu.gyroscope_bias_sigma0, sba = model.sim.imu.accelerometer_bias_sigma0;
  P.block<3, 3>(pf::kBg, pf::kBg).diagonal().setConstant(sbg * sbg);
  P.block<3, 3>(pf::kBa, pf::kBa).diagonal().setConstant(sba * sba);
  // A zero σ stays a tiny one: the state then carries no information and no error.
  auto var = [](double sigma) { return std::max(sigma * sigma, 1e-18); };
  if (sync)
    for (int g = 0; g < ng; ++g) {
      P(s_static(g), s_static(g)) = var(model.sync_static_sigma_m);
      P(s_drift(g), s_drift(g)) = var(model.sync_drift_sigma_m);
    }
  if (clock) {
    P.block<2, 2>(i_clock, i_clock) = model.clock_p0;
    P(i_clock + 1, i_clock + 1) = std::max(P(i_clock + 1, i_clock + 1), 1e-18);
  }
  if (common) P(i_common, i_common) = var(model.common_static_sigma_m);
  if (survey)
    for (int g = 0; g < ng; ++g) {
      P(i_survey + 3 * g, i_survey + 3 * g) = var(model.survey_horizontal_sigma_m);
      P(i_survey + 3 * g + 1, i_survey + 3 * g + 1) = var(model.survey_horizontal_sigma_m);
      P(i_survey + 3 * g + 2, i_survey + 3 * g + 2) = var(model.survey_vertical_sigma_m);
    }
  if (nlos)
    for (int g = 0; g < ng; ++g) P(i_nlos + g, i_nlos + g) = s_nlos2;

  auto specific_force = [](const sim::TruthSample& t) -> Eigen::Vector3d {
    return t.q_BtoW.conjugate() * (t.a_BinW - pf::gravity_W());
  };
  std::vector<PcrbSample> out;
  out.reserve(static_cast<std::size_t>(end / period) + 1);
  auto record = [&](const sim::TruthSample& t) {
    const Eigen::Matrix3d R = t.q_BtoW.toRotationMatrix();
    // Antenna: p_B + R Exp(dth) l ~ p_B + R l - R [l]x dth.
    Eigen::Matrix<double, 2, 6> J;
    J.leftCols<3>() = (-R * pf::so3::skew(model.p_AinB)).topRows<2>();
    J.rightCols<3>() = Eigen::Matrix<double, 2, 3>::Identity();
    Eigen::Matrix<double, 6, 6> C;
    C << P.block<3, 3>(pf::kTh, pf::kTh), P.block<3, 3>(pf::kTh, pf::kP), P.block<3, 3>(pf::kP, pf::kTh),
        P.block<3, 3>(pf::kP, pf::kP);
    // The attitude error in W (R dth): roll/pitch-like xy and yaw z.
    const Eigen::Matrix3d CthW = R * P.block<3, 3>(pf::kTh, pf::kTh) * R.transpose();
    PcrbSample s;
    s.stamp_ns = t.stamp_ns;
    s.base_xy_m = std::sqrt(P(pf::kP, pf::kP) + P(pf::kP + 1, pf::kP + 1));
    s.antenna_xy_m = std::sqrt((J * C * J.transpose()).trace());
    s.tilt_rad = std::sqrt(CthW(0, 0) + CthW(1, 1));
    s.yaw_rad = std::sqrt(CthW(2, 2));
    out.push_back(s);
  };

  // Joseph form: stays symmetric positive definite across the prior's 1e12 spread.
  auto scalar_update = [&](const Eigen::RowVectorXd& H, double sigma) {
    const Eigen::VectorXd PHt = P * H.transpose();
    const Eigen::VectorXd K = PHt / (H.dot(PHt) + sigma * sigma);
    const Eigen::MatrixXd IKH = Eigen::MatrixXd::Identity(n, n) - K * H;
    P = IKH * P * IKH.transpose() + (sigma * sigma) * K * K.transpose();
  };
  const time::Ns odom_period = model.sim.wheel_odom.period_ns();
  std::size_t next_epoch = 0;
  sim::TruthSample t0 = traj.at(0);
  for (time::Ns k = 0;; ++k) {
    const time::Ns stamp = k * period;
    if (stamp > end) break;
    const sim::TruthSample t1 = k == 0 ? t0 : traj.at(stamp);
    if (k > 0) {
      // The error transition of pose_fusion's propagate(), at the truth.
      const Eigen::Vector3d w = 0.5 * (t0.w_BinB + t1.w_BinB);
      const Eigen::Vector3d acc = 0.5 * (specific_force(t0) + specific_force(t1));
      const Eigen::Matrix3d Rm = t0.q_BtoW.toRotationMatrix() * pf::so3::exp_R(0.5 * w * dt);
      const Eigen::Matrix<double, 15, 15> F = pf::error_transition(Rm, acc, w, dt);
      // [F 0; 0 A] P [F 0; 0 A]^T + blkdiag(Q, q).
      P.topLeftCorner<15, 15>() = F * P.topLeftCorner<15, 15>() * F.transpose() + Q;
      if (m > 0) {
        double phi_nlos = 1.0;
        if (nlos) {
          const Eigen::Vector3d a0 = t0.p_BinW + t0.q_BtoW * model.p_AinB, a1 = t1.p_BinW + t1.q_BtoW * model.p_AinB;
          phi_nlos = std::exp(-(a1 - a0).head<2>().norm() / model.nlos_excess_correlation_m);
          d.tail(ng).setConstant(phi_nlos);
        }
        Eigen::MatrixXd Pnx = F * P.topRightCorner(15, m);
        A_right(Pnx);
        P.topRightCorner(15, m) = Pnx;
        P.bottomLeftCorner(m, 15) = Pnx.transpose();
        Eigen::MatrixXd Pxx = P.bottomRightCorner(m, m);
        A_left(Pxx);
        A_right(Pxx);
        P.bottomRightCorner(m, m) = Pxx;
        if (sync)
          for (int g = 0; g < ng; ++g) P(s_drift(g), s_drift(g)) += q_drift;
        if (clock) P.block<2, 2>(i_clock, i_clock) += model.clock_q;
        if (nlos)
          for (int g = 0; g < ng; ++g) P(i_nlos + g, i_nlos + g) += s_nlos2 * (1.0 - phi_nlos * phi_nlos);
      }
    }
    const Eigen::Matrix3d R = t1.q_BtoW.toRotationMatrix();
    // Wheel odometry at its stamps: the body velocity R^T v.
    if (model.use_odometry && stamp % odom_period == 0) {
      pf::NavState x;
      x.R_BtoW = R;
      x.v_BinW = t1.v_BinW;
      const auto L = pf::body_velocity_model(x, Eigen::Vector3d::Zero(), 1.0, false, 1.0);
      const double vx = std::fabs((R.transpose() * t1.v_BinW).x());
      const double sv = model.sim.wheel_odom.v_noise_mps, ss = model.sim.wheel_odom.slip_scale_sigma * vx;
      const Eigen::Vector3d sigma(std::sqrt(sv * sv + ss * ss), sv, sv);
      for (int a = 0; a < 3; ++a) {
        Eigen::RowVectorXd H = Eigen::RowVectorXd::Zero(n);
        H.head<15>() = L.H.row(a);
        scalar_update(H, sigma(a));
      }
    }
    // Epochs up to this stamp: one scalar update per gNB range.
    while (next_epoch < epochs.size() && epochs[next_epoch].stamp_ns <= stamp) {
      const RangeBoundEpoch& e = epochs[next_epoch];
      const Eigen::Vector3d pA = t1.p_BinW + R * model.p_AinB;
      for (const auto& [id, sigma] : e.sigma_m) {
        const auto it = index.find(id);
        if (it == index.end()) continue;  // a column without a cell: not ours to bound
        const int g = it->second;
        const Eigen::Vector3d u = (pA - model.gnb.at(id)).normalized();
        Eigen::RowVectorXd H = Eigen::RowVectorXd::Zero(n);
        H.segment<3>(pf::kTh) = -u.transpose() * R * pf::so3::skew(model.p_AinB);
        H.segment<3>(pf::kP) = u.transpose();
        if (sync) {
          H(s_static(g)) = 1.0;
          H(s_drift(g)) = 1.0;
        }
        if (clock) H(i_clock) = 1.0;
        if (common) H(i_common) = 1.0;
        if (survey) H.segment<3>(i_survey + 3 * g) = -u.transpose();
        if (nlos && std::find(e.nlos_ids.begin(), e.nlos_ids.end(), id) != e.nlos_ids.end()) H(i_nlos + g) = 1.0;
        scalar_update(H, sigma);
      }
      ++next_epoch;
    }
    P = 0.5 * (P + P.transpose()).eval();
    record(t1);
    t0 = t1;
  }
  return out;
}

void write_pcrb_csv(const std::string& path, const std::vector<PcrbSample>& samples) {
  std::ostringstream os;
  os << "stamp_s,base_xy_m,antenna_xy_m,tilt_rad,yaw_rad\n";
  char line[160];
  for (const auto& s : samples) {
    std::snprintf(line, sizeof line, "%.9f,%.6g,%.6g,%.6g,%.6g\n", time::to_sec(s.stamp_ns), s.base_xy_m,
                  s.antenna_xy_m, s.tilt_rad, s.yaw_rad);
    os << line;
  }
  detail::write_file_atomic(path, os.str());
}

std::vector<PcrbSample> read_pcrb_csv(const std::string& path) {
  const auto csv = detail::read_numeric_csv(path);
  const int ct = csv.column("stamp_s"), cb = csv.column("base_xy_m"), ca = csv.column("antenna_xy_m"),
            cti = csv.column("tilt_rad"), cy = csv.column("yaw_rad");
  if (ct < 0 || cb < 0 || ca < 0 || cti < 0 || cy < 0)
    throw std::runtime_error(path + ": header must have stamp_s, base_xy_m, antenna_xy_m, tilt_rad, yaw_rad");
  std::vector<PcrbSample> out;
  out.reserve(csv.rows.size());
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const auto& r = csv.rows[i];
    if (!std::isfinite(r[ct])) throw std::runtime_error(path + ": data row " + std::to_string(i + 1) + ": no stamp_s");
    out.push_back({time::from_sec(r[ct]), r[cb], r[ca], r[cti], r[cy]});
  }
  return out;
}

PcrbStats pcrb_rms(const std::vector<PcrbSample>& s, time::Ns t_from, time::Ns t_to) {
  PcrbStats st;
  double sb = 0.0, sa = 0.0;
  for (const auto& x : s)
    if (x.stamp_ns >= t_from && x.stamp_ns <= t_to && x.yaw_rad <= kPcrbMaxYawRad && std::isfinite(x.base_xy_m) &&
        std::isfinite(x.antenna_xy_m)) {
      sb += x.base_xy_m * x.base_xy_m;
      sa += x.antenna_xy_m * x.antenna_xy_m;
      ++st.samples;
    }
  const double nn = static_cast<double>(st.samples);
  st.base_rms_m = st.samples ? std::sqrt(sb / nn) : std::nan("");
  st.antenna_rms_m = st.samples ? std::sqrt(sa / nn) : std::nan("");
  return st;
}

std::size_t write_pcrb(const std::string& run_dir, const std::string& scenario_name, PcrbModel model) {
  const std::string sdir = run_dir + "/" + scenario_name;
  const auto epochs = read_range_bounds(sdir + "/bound.csv");
  // A run cut short (batch_runner --duration) ends with its last epoch.
  if (!epochs.empty() && (model.end_ns == 0 || epochs.back().stamp_ns < model.end_ns))
    model.end_ns = epochs.back().stamp_ns;
  const auto samples = radio_inertial_pcrb(model, epochs);
  write_pcrb_csv(sdir + "/pcrb.csv", samples);
  return samples.size();
}

}  // namespace nr5g::eval
