// Harness msg_convert: every message -> core conversion (common/nav_msg,
// common/radio_msg) on CDR bytes a hostile writer can send. Each record's
// tag picks the wire type; the sample is decoded with the DDS layer's type
// support, converted as the shells convert it, and checked: the core struct
// carries the wire values bit for bit, the radio structs convert back to the
// same wire values, the validator accepts only finite samples, the RSSI
// pose's planar rule holds.
#include <cstring>

#include "fuzz_util.hpp"
#include "nr5g/nav/validate.hpp"
#include "nr5g/nav_msg/convert.hpp"
#include "nr5g/radio_msg/convert.hpp"

namespace {

using namespace nr5g;

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same(const Eigen::Vector3d& e, const msg::Vector3& m) {
  return same(e.x(), m.x()) && same(e.y(), m.y()) && same(e.z(), m.z());
}

void imu(const uint8_t* b, std::size_t n) {
  msg::ImuBatch m;
  if (!fuzz::decode(b, n, m)) return;
  for (const auto& s : m.samples()) {
    const nav::ImuSample c = nav_msg::from_msg(s);
    NR5G_FUZZ_REQUIRE(c.stamp_ns == s.header().stamp_ns() && same(c.f_B, s.f_B()) && same(c.w_B, s.w_B()));
    if (!nav::invalid(c)) NR5G_FUZZ_REQUIRE(fuzz::finite(c.f_B) && fuzz::finite(c.w_B));
  }
}

void odom(const uint8_t* b, std::size_t n) {
  msg::WheelOdomBatch m;
  if (!fuzz::decode(b, n, m)) return;
  for (const auto& s : m.samples()) {
    const nav::OdomSample c = nav_msg::from_msg(s);
    NR5G_FUZZ_REQUIRE(c.stamp_ns == s.header().stamp_ns() && same(c.v_B, s.v_B()) && same(c.w_B, s.w_B()));
    // w_sigma_radps is carried but no estimator reads it: not validated.
    if (!nav::invalid(c))
      NR5G_FUZZ_REQUIRE(fuzz::finite(c.v_B) && fuzz::finite(c.w_B) && std::isfinite(c.v_sigma_mps) &&
                        c.v_sigma_mps > 0);
  }
}

void check_fix(const nav::PositionFix& f) {
  if (!nav::invalid(f, f.planar)) {
    NR5G_FUZZ_REQUIRE(fuzz::finite(f.p_inW.head<2>()));
    NR5G_FUZZ_REQUIRE(fuzz::finite(f.cov.topLeftCorner<2, 2>()));
  }
}

void ue_fix(const uint8_t* b, std::size_t n) {
  msg::UeFix m;
  if (!fuzz::decode(b, n, m)) return;
  const nav::PositionFix f = nav_msg::from_msg(m);
  NR5G_FUZZ_REQUIRE(f.stamp_ns == m.header().stamp_ns() && same(f.p_inW, m.p_AinW()));
  for (int i = 0; i < 9; ++i) NR5G_FUZZ_REQUIRE(same(f.cov(i / 3, i % 3), m.cov()[static_cast<std::size_t>(i)]));
  NR5G_FUZZ_REQUIRE(f.point == nav::FixPoint::Antenna && !f.planar);
  check_fix(f);
}

void poses(const uint8_t* b, std::size_t n) {
  msg::PoseEstimateBatch m;
  if (!fuzz::decode(b, n, m)) return;
  for (const auto& s : m.samples()) {
    const nav::PositionFix f = nav_msg::position_of(s);
    NR5G_FUZZ_REQUIRE(f.stamp_ns == s.header().stamp_ns() && same(f.p_inW, s.p_BinW()));
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        NR5G_FUZZ_REQUIRE(same(f.cov(i, j), s.pose_cov()[static_cast<std::size_t>(6 * i + j)]));
    check_fix(f);
  }
}

void rssi_pose(const uint8_t* b, std::size_t n) {
  msg::RssiPose m;
  if (!fuzz::decode(b, n, m)) return;
  const nav::PositionFix f = nav_msg::from_msg(m);
  NR5G_FUZZ_REQUIRE(same(f.p_inW, m.p_BinW()));
  const double czz = m.cov()[8];
  NR5G_FUZZ_REQUIRE(f.planar == !(std::isfinite(czz) && czz > 0.0));
  if (f.planar)
    NR5G_FUZZ_REQUIRE(f.cov(2, 2) == 1.0 && f.cov(0, 2) == 0.0 && f.cov(1, 2) == 0.0 && f.cov(2, 0) == 0.0 &&
                      f.cov(2, 1) == 0.0);
  check_fix(f);
}

void cell_info(const uint8_t* b, std::size_t n) {
  msg::CellInfo m;
  if (!fuzz::decode(b, n, m)) return;
  const radio::CellConfig c = radio_msg::from_msg(m);
  NR5G_FUZZ_REQUIRE(c.gnb_id == m.gnb_id() && same(c.p_GinW, m.p_GinW()) && c.n_id == m.prs_id() &&
                    c.slot_offset == m.slot() && same(c.tx_power_dbm, m.tx_power_dbm()) &&
                    same(c.antenna_gain_dbi, m.antenna_gain_dbi()));
  const msg::CellInfo back =
      radio_msg::to_msg(radio::RadioConfig{}, c, m.n_cells(), m.header().stamp_ns(), m.version());
  NR5G_FUZZ_REQUIRE(back.gnb_id() == m.gnb_id() && back.prs_id() == m.prs_id() && same(c.p_GinW, back.p_GinW()));
}

void prs(const uint8_t* b, std::size_t n) {
  msg::PrsObservation m;
  if (!fuzz::decode(b, n, m)) return;
  const radio::PrsObservation o = radio_msg::from_msg(m);
  NR5G_FUZZ_REQUIRE(o.res.size() == m.re().size() && o.gnb_id == m.gnb_id() && o.stamp_ns == m.header().stamp_ns());
  msg::PrsObservation back;
  try {
    radio_msg::to_msg(o, m.robot_id(), back);
  } catch (const std::length_error&) {
    // Only an observation beyond the IDL bound (the generated deserialize
    // does not check sequence bounds) may be refused.
    NR5G_FUZZ_REQUIRE(o.res.size() > msg::MAX_PRS_RE);
    return;
  }
  NR5G_FUZZ_REQUIRE(back.re().size() == m.re().size() && same(back.toa_s(), m.toa_s()) &&
                    same(back.toa_sigma_s(), m.toa_sigma_s()) && same(back.noise_per_re_dbm(), m.noise_per_re_dbm()) &&
                    std::memcmp(&back.csi_rssi_dbm(), &m.csi_rssi_dbm(), sizeof(float)) == 0);
  if (m.kind() == msg::PRS_WAVEFORM || m.kind() == msg::PRS_MEASUREMENT) NR5G_FUZZ_REQUIRE(back.kind() == m.kind());
  for (std::size_t i = 0; i < m.re().size(); ++i)
    NR5G_FUZZ_REQUIRE(std::memcmp(&back.re()[i], &m.re()[i], sizeof(float) * 2) == 0);
}

void measurements(const uint8_t* b, std::size_t n) {
  msg::UeMeasurements m;
  if (!fuzz::decode(b, n, m)) return;
  const radio::MeasurementEpoch e = radio_msg::from_msg(m);
  NR5G_FUZZ_REQUIRE(e.gnbs.size() == m.gnbs().size() && e.stamp_ns == m.header().stamp_ns());
  msg::UeMeasurements back;
  radio_msg::to_msg(e, m.robot_id(), back);
  NR5G_FUZZ_REQUIRE(back.gnbs().size() == std::min<std::size_t>(m.gnbs().size(), msg::MAX_GNB));
  for (std::size_t i = 0; i < back.gnbs().size(); ++i) {
    const auto &a = m.gnbs()[i], &z = back.gnbs()[i];
    NR5G_FUZZ_REQUIRE(a.gnb_id() == z.gnb_id() && a.flags() == z.flags() && a.reject_reason() == z.reject_reason() &&
                      same(a.range_m(), z.range_m()) && same(a.range_sigma_m(), z.range_sigma_m()) &&
                      same(a.rssi_dbm(), z.rssi_dbm()) && same(a.nlos_score(), z.nlos_score()) &&
                      same(a.pru_correction_m(), z.pru_correction_m()));
  }
}

void pru(const uint8_t* b, std::size_t n) {
  msg::PruCorrections m;
  if (!fuzz::decode(b, n, m)) return;
  const radio::PruCorrections c = radio_msg::from_msg(m);
  NR5G_FUZZ_REQUIRE(c.gnbs.size() == m.gnbs().size() && same(c.p_surveyed, m.p_surveyed()));
  msg::PruCorrections back;
  radio_msg::to_msg(c, back);
  NR5G_FUZZ_REQUIRE(back.gnbs().size() == std::min<std::size_t>(m.gnbs().size(), msg::MAX_GNB));
  for (std::size_t i = 0; i < back.gnbs().size(); ++i)
    NR5G_FUZZ_REQUIRE(back.gnbs()[i].gnb_id() == m.gnbs()[i].gnb_id() &&
                      same(back.gnbs()[i].correction_m(), m.gnbs()[i].correction_m()) &&
                      same(back.gnbs()[i].sigma_m(), m.gnbs()[i].sigma_m()));
}

}  // namespace

NR5G_FUZZ_TARGET(msg_convert) {
  using namespace nr5g;
  fuzz::Records records(data, size);
  uint8_t tag;
  const uint8_t* b;
  std::size_t n;
  while (records.next(tag, b, n)) {
    switch (tag % fuzz::kTags) {
      case fuzz::kImu:
        imu(b, n);
        break;
      case fuzz::kOdom:
        odom(b, n);
        break;
      case fuzz::kUeFix:
        ue_fix(b, n);
        break;
      case fuzz::kPoses:
        poses(b, n);
        break;
      case fuzz::kRssiPose:
        rssi_pose(b, n);
        break;
      case fuzz::kCellInfo:
        cell_info(b, n);
        break;
      case fuzz::kPrs:
        prs(b, n);
        break;
      case fuzz::kMeasurements:
        measurements(b, n);
        break;
      case fuzz::kPru:
        pru(b, n);
        break;
      default:
        break;
    }
  }
  return 0;
}
