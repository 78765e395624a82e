// The radio-inertial PCRB core (pcrb.hpp): bound.csv parsing and its errors,
// the CSV round trip, and the bound's behaviour (more information, smaller
// bound; an outage grows it; it returns with the signals). Efficiency of the
// smoother against it: tests/factor_graph/smoother_test.cpp.
#include <fstream>

#include <gtest/gtest.h>

#include "nr5g/evaluator/pcrb.hpp"
#include "nr5g/evaluator/report.hpp"
#include "synthetic_run.hpp"

using namespace nr5g;
using namespace nr5g::eval;

namespace {

PcrbModel paper_like_model(double duration_s) {
  PcrbModel m;
  m.gnb = {{1, {800, -800, 25}}, {2, {-800, -800, 25}}, {3, {1000, 0, 25}}, {4, {-700, 700, 25}}, {5, {300, 900, 25}}};
  m.end_ns = time::from_sec(duration_s);
  return m;
}

std::vector<RangeBoundEpoch> epochs_every(double period_s, double duration_s, double sigma_m, double outage_from_s = -1,
                                          double outage_to_s = -1) {
  std::vector<RangeBoundEpoch> out;
  const time::Ns period = time::from_sec(period_s);
  for (time::Ns t = period; t <= time::from_sec(duration_s); t += period) {
    RangeBoundEpoch e;
    e.stamp_ns = t;
    const double ts = time::to_sec(t);
    if (!(ts >= outage_from_s && ts < outage_to_s))
      for (uint32_t id = 1; id <= 5; ++id) e.sigma_m.emplace_back(id, sigma_m);
    out.push_back(std::move(e));
  }
  return out;
}

double at(const std::vector<PcrbSample>& s, double t_s, double PcrbSample::*field) {
  for (const auto& x : s)
    if (x.stamp_ns >= time::from_sec(t_s)) return x.*field;
  return std::nan("");
}

}  // namespace

TEST(Pcrb, ReadsTheCrlbColumnsOfBoundCsvAndNamesWhatIsMissing) {
  test::TempDir tmp("pcrb_read");
  const auto good = tmp.path / "bound.csv";
  std::ofstream(good) << "stamp_s,epoch,n_gnbs,peb_m,heb_m,crlb_m_gnb1,crlb_m_gnb7,snr_out_db_gnb1\n"
                      << "0.04,1,2,0.1,0.05,0.001,0.002,70\n"
                      << "0.08,2,1,0.1,0.05,nan,0.003,70\n"
                      << "0.12,3,0,nan,nan,,,\n";
  const auto e = read_range_bounds(good.string());
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0].stamp_ns, time::from_sec(0.04));
  ASSERT_EQ(e[0].sigma_m.size(), 2u);
  EXPECT_EQ(e[0].sigma_m[1].first, 7u);
  EXPECT_DOUBLE_EQ(e[0].sigma_m[1].second, 0.002);
  ASSERT_EQ(e[1].sigma_m.size(), 1u);  // the NaN CRLB (gNB silent) is not a measurement
  EXPECT_EQ(e[1].sigma_m[0].first, 7u);
  EXPECT_TRUE(e[2].sigma_m.empty());

  const auto no_crlb = tmp.path / "no_crlb.csv";
  std::ofstream(no_crlb) << "stamp_s,heb_m\n0.04,0.1\n";
  try {
    read_range_bounds(no_crlb.string());
    FAIL() << "no CRLB column accepted";
  } catch (const std::runtime_error& ex) {
    EXPECT_NE(std::string(ex.what()).find("crlb_m_gnb"), std::string::npos) << ex.what();
    EXPECT_NE(std::string(ex.what()).find("no_crlb.csv"), std::string::npos) << ex.what();
  }
  const auto no_stamp = tmp.path / "no_stamp.csv";
  std::ofstream(no_stamp) << "stamp_s,crlb_m_gnb1\n,0.1\n";
  EXPECT_THROW(read_range_bounds(no_stamp.string()), std::runtime_error);
  EXPECT_THROW(read_range_bounds((tmp.path / "absent.csv").string()), std::runtime_error);
}

TEST(Pcrb, CsvRoundTripAndSegmentRms) {
  test::TempDir tmp("pcrb_csv");
  std::vector<PcrbSample> s;
  for (int k = 0; k < 10; ++k)
    s.push_back({time::from_sec(0.005 * k), 0.001 * (k + 1), 0.0005, 1e-3, k < 2 ? 1.0 : 0.01});
  const auto f = (tmp.path / "pcrb.csv").string();
  write_pcrb_csv(f, s);
  const auto r = read_pcrb_csv(f);
  ASSERT_EQ(r.size(), s.size());
  EXPECT_EQ(r[3].stamp_ns, s[3].stamp_ns);
  EXPECT_NEAR(r[3].base_xy_m, 0.004, 1e-9);
  // Samples before the heading is known (yaw bound > 0.1 rad) are not scored.
  const auto st = pcrb_rms(r);
  EXPECT_EQ(st.samples, 8u);
  double sum = 0;
  for (int k = 2; k < 10; ++k) sum += 1e-6 * (k + 1) * (k + 1);
  EXPECT_NEAR(st.base_rms_m, std::sqrt(sum / 8), 1e-9);
  EXPECT_NEAR(st.antenna_rms_m, 0.0005, 1e-9);
  EXPECT_TRUE(std::isnan(pcrb_rms(r, time::from_sec(10), time::from_sec(11)).base_rms_m));
  const auto bad = (tmp.path / "bad.csv").string();
  std::ofstream(bad) << "stamp_s,base_xy_m\n0,1\n";
  EXPECT_THROW(read_pcrb_csv(bad), std::runtime_error);
}

TEST(Pcrb, MoreInformationGivesASmallerBoundAndAnOutageGrowsIt) {
  const double T = 40.0;
  const PcrbModel m = paper_like_model(T);
  const auto base = radio_inertial_pcrb(m, epochs_every(0.04, T, 0.002));
  ASSERT_EQ(base.size(), static_cast<std::size_t>(T * 200) + 1);
  for (const auto& x : base) {
    ASSERT_TRUE(std::isfinite(x.base_xy_m) && std::isfinite(x.antenna_xy_m) && std::isfinite(x.tilt_rad));
    ASSERT_GT(x.antenna_xy_m, 0.0);
  }
  // Once moving the antenna is bounded below the per-epoch fix (~0.2 * 2 mm / 1 mm geometry).
  const double ant_30 = at(base, 30.0, &PcrbSample::antenna_xy_m);
  EXPECT_LT(ant_30, 0.002);
  // Halving the range sigma shrinks the bound; without odometry it grows.
  const auto precise = radio_inertial_pcrb(m, epochs_every(0.04, T, 0.001));
  EXPECT_LT(at(precise, 30.0, &PcrbSample::antenna_xy_m), 0.9 * ant_30);
  PcrbModel no_odo = m;
  no_odo.use_odometry = false;
  const auto wheels_off = radio_inertial_pcrb(no_odo, epochs_every(0.04, T, 0.002));
  EXPECT_GE(at(wheels_off, 30.0, &PcrbSample::base_xy_m), at(base, 30.0, &PcrbSample::base_xy_m));
  // A 5 s outage of every gNB: the bound grows during it and is back within 2 s after.
  const auto outage = radio_inertial_pcrb(m, epochs_every(0.04, T, 0.002, 25.0, 30.0));
  EXPECT_GT(at(outage, 29.9, &PcrbSample::antenna_xy_m), 10.0 * at(base, 29.9, &PcrbSample::antenna_xy_m));
  EXPECT_LT(at(outage, 32.0, &PcrbSample::antenna_xy_m), 1.5 * at(base, 32.0, &PcrbSample::antenna_xy_m));
  // gNB sync error (static 2 ns = 0.6 m per gNB): the bound rises far above
  // the CRLB's, though not to 0.6 m: with the relative track known from the
  // IMU, the ranges' curvature (|dp_perp|^2 / 2r, 0.2 m over 20 m at 1 km)
  // makes the offsets observable over the run.
  PcrbModel sync = m;
  sync.sync_static_sigma_m = 0.6;
  const auto synced = radio_inertial_pcrb(sync, epochs_every(0.04, T, 0.002));
  EXPECT_GT(at(synced, 30.0, &PcrbSample::antenna_xy_m), 10.0 * ant_30);
  EXPECT_LT(at(synced, 30.0, &PcrbSample::antenna_xy_m), 0.6);
}

TEST(Pcrb, ReportScoresEachEstimateAgainstTheBoundOverItsOwnSpan) {
  test::TempDir tmp("pcrb_report");
  test::make_synthetic_run(tmp.path);
  // A bound of 2 cm before 5 s and 1 cm after, at 200 Hz over the run.
  std::vector<PcrbSample> s;
  for (time::Ns t = 0; t <= test::kEndNs; t += 5'000'000)
    s.push_back({t, t < test::kEndNs / 2 ? 0.02 : 0.01, 0.005, 1e-3, 1e-3});
  write_pcrb_csv((tmp.path / "paper_fr1" / "pcrb.csv").string(), s);
  const auto rep = evaluate_run(tmp.path.string());
  ASSERT_EQ(rep.scenarios.size(), 1u);
  const auto& sc = rep.scenarios[0];
  ASSERT_TRUE(sc.have_pcrb);
  const auto* d = rep.profile(sc, "default");
  ASSERT_NE(d, nullptr);
  for (const auto& e : d->estimates) {
    if (e.name == "ue_fix") {
      EXPECT_FALSE(e.have_pcrb);  // scored at the antenna against the HEB, not this bound
      continue;
    }
    ASSERT_TRUE(e.have_pcrb) << e.name;
    EXPECT_NEAR(e.pcrb_whole.base_rms_m, std::sqrt(0.5 * (0.02 * 0.02 + 0.01 * 0.01)), 2e-4) << e.name;
  }
  const std::string table = console_tables(rep);
  EXPECT_NE(table.find("PCRB radio-inertial, base"), std::string::npos) << table;
}

TEST(Pcrb, ReadsTheNlosLabelsOfBoundCsvAndTakesAFileWithoutThemAsLos) {
  test::TempDir tmp("pcrb_nlos");
  const auto f = tmp.path / "bound.csv";
  std::ofstream(f) << "stamp_s,crlb_m_gnb1,crlb_m_gnb2,nlos_gnb1,nlos_gnb2\n"
                   << "0.1,0.01,0.02,0,1\n"
                   << "0.2,0.01,nan,1,nan\n";
  const auto e = read_range_bounds(f.string());
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].nlos_ids, std::vector<uint32_t>{2});
  EXPECT_EQ(e[1].nlos_ids, std::vector<uint32_t>{1});
  const auto old = tmp.path / "old.csv";
  std::ofstream(old) << "stamp_s,crlb_m_gnb1\n0.1,0.01\n";
  EXPECT_TRUE(read_range_bounds(old.string())[0].nlos_ids.empty());
}

// The closed form of the log-normal's location Fisher information against
// a numeric one: ∫ p (∂x log p)² dx with the score by central differences
// of log p itself, on a log-spaced grid.
TEST(Pcrb, NlosShiftSigmaIsTheLogNormalsLocationFisherInformation) {
  for (const auto& [mu_lg, sigma_lg] : {std::pair{-7.43, 0.48}, {-7.0, 0.2}, {-8.0, 1.0}}) {
    const double mu = mu_lg * std::log(10.0), sg = sigma_lg * std::log(10.0);
    auto log_p = [&](double x) {
      const double z = (std::log(x) - mu) / sg;
      return -std::log(x * sg * std::sqrt(2 * M_PI)) - 0.5 * z * z;
    };
    double j = 0.0;
    const int n = 40000;
    const double lo = mu - 9 * sg, hi = mu + 9 * sg;
    for (int k = 0; k < n; ++k) {
      const double lx = lo + (hi - lo) * (k + 0.5) / n, x = std::exp(lx), dx = x * (hi - lo) / n;
      const double h = 1e-5 * x;
      const double score = (log_p(x + h) - log_p(x - h)) / (2 * h);
      j += std::exp(log_p(x)) * score * score * dx;
    }
    EXPECT_NEAR(nlos_shift_sigma(mu_lg, sigma_lg), 1.0 / std::sqrt(j), 1e-4 / std::sqrt(j)) << mu_lg << " " << sigma_lg;
    // Below the log-normal's own σ (the Gaussian of the same variance knows less).
    const double sd = std::exp(mu + 0.5 * sg * sg) * std::sqrt(std::expm1(sg * sg));
    EXPECT_LT(nlos_shift_sigma(mu_lg, sigma_lg), sd);
  }
  EXPECT_EQ(nlos_shift_sigma(-7.0, 0.0), 0.0);  // a known excess
}

// Each nuisance block of the realistic world costs information, and each is
// wired as the model says: limits where two blocks are the same model agree.
TEST(Pcrb, TheWorldsErrorStatesEachWidenTheBoundAsTheirModelSays) {
  const double T = 30.0;
  const PcrbModel m = paper_like_model(T);
  const auto epochs = epochs_every(0.1, T, 0.05);
  auto ant = [&](const PcrbModel& model, const std::vector<RangeBoundEpoch>& e) {
    return at(radio_inertial_pcrb(model, e), 25.0, &PcrbSample::antenna_xy_m);
  };
  const double base = ant(m, epochs);

  // A UE clock offset common to every range: TDoA information remains.
  PcrbModel common = m;
  common.common_static_sigma_m = 30.0;
  const double with_common = ant(common, epochs);
  EXPECT_GT(with_common, 1.05 * base);
  EXPECT_LT(with_common, 1.0);
  // The clock's two states with no frequency error and no decay are that constant.
  PcrbModel clock = m;
  clock.clock_p0 << 900.0, 0.0, 0.0, 0.0;
  EXPECT_NEAR(ant(clock, epochs), with_common, 1e-6 * with_common);
  // A frequency error on top (20 ppb, tracked over 1 s / 10 s): more unknown.
  PcrbModel wander = clock;
  {
    const double a = 1.0, c = 0.1, sf = 0.02e-6 * 299792458.0;  // c·σ_f in m/s
    wander.clock_p0(0, 0) += sf * sf / (a * (a + c));
    wander.clock_p0(0, 1) = wander.clock_p0(1, 0) = sf * sf / (a + c);
    wander.clock_p0(1, 1) = sf * sf;
    const double dt = 0.005;
    wander.clock_phi << std::exp(-a * dt), dt, 0.0, std::exp(-c * dt);
    wander.clock_q << 0.0, 0.0, 0.0, sf * sf * (1 - std::exp(-2 * c * dt));
  }
  EXPECT_GT(ant(wander, epochs), with_common);

  // Survey error of the announced positions.
  PcrbModel survey = m;
  survey.survey_horizontal_sigma_m = survey.survey_vertical_sigma_m = 0.5;
  EXPECT_GT(ant(survey, epochs), 1.05 * base);
  survey.survey_horizontal_sigma_m = survey.survey_vertical_sigma_m = 1e-9;
  EXPECT_NEAR(ant(survey, epochs), base, 1e-6 * base);

  // NLoS excess: no NLoS epoch, the same bound; every link NLoS with a
  // correlation far beyond the run is a static offset per gNB, the sync model.
  PcrbModel nlos = m;
  nlos.nlos_excess_sigma_m = 2.4;
  nlos.nlos_excess_correlation_m = 1e12;
  EXPECT_NEAR(ant(nlos, epochs), base, 1e-9 * base);
  auto all_nlos = epochs;
  for (auto& e : all_nlos)
    for (const auto& [id, s] : e.sigma_m) e.nlos_ids.push_back(id);
  PcrbModel sync = m;
  sync.sync_static_sigma_m = 2.4;
  const double as_sync = ant(sync, epochs);
  EXPECT_NEAR(ant(nlos, all_nlos), as_sync, 1e-4 * as_sync);
  // Correlated over 36 m only: the excess decorrelates as the robot drives,
  // and the bound sits between the static offset and the LoS world.
  nlos.nlos_excess_correlation_m = 36.0;
  const double decorrelating = ant(nlos, all_nlos);
  EXPECT_GT(decorrelating, base);
  EXPECT_NE(decorrelating, as_sync);
}
