#include "nr5g/radio_msg/convert.hpp"

#include <stdexcept>

namespace nr5g::radio_msg {

msg::CellInfo to_msg(const radio::RadioConfig& radio, const radio::CellConfig& cell, uint32_t n_cells, int64_t stamp_ns,
                     uint32_t version) {
  msg::CellInfo m;
  m.gnb_id(cell.gnb_id);
  m.n_cells(n_cells);
  m.version(version);
  m.header().stamp_ns(stamp_ns);
  m.pci(cell.n_id % 1008);
  m.prs_id(cell.n_id);
  msg::Vector3 p;
  p.x(cell.p_GinW.x());
  p.y(cell.p_GinW.y());
  p.z(cell.p_GinW.z());
  m.p_GinW(p);
  const auto& n = radio.numerology;
  m.carrier_hz(n.carrier_hz);
  m.scs_hz(n.scs_hz());
  m.fft_size(static_cast<uint32_t>(n.n_fft));
  m.sample_rate_hz(n.sample_rate_hz());
  m.n_prb(static_cast<uint32_t>(radio.prs.n_prb));
  m.comb_size(static_cast<uint32_t>(radio.prs.comb));
  m.re_offset(static_cast<uint32_t>(radio.prs.k_offset));
  m.first_symbol(static_cast<uint32_t>(radio.prs.l_start));
  m.n_symbols(static_cast<uint32_t>(radio.prs.n_symbols));
  m.slot(cell.slot_offset);
  m.epoch_rate_hz(radio.epoch_hz);
  m.tx_power_dbm(cell.tx_power_dbm);
  m.antenna_gain_dbi(cell.antenna_gain_dbi);
  m.standard_numerology(!radio.nonstandard_scs);
  return m;
}

radio::CellConfig from_msg(const msg::CellInfo& m) {
  radio::CellConfig c;
  c.gnb_id = m.gnb_id();
  c.p_GinW = Eigen::Vector3d(m.p_GinW().x(), m.p_GinW().y(), m.p_GinW().z());
  c.n_id = m.prs_id();
  c.slot_offset = m.slot();
  c.tx_power_dbm = m.tx_power_dbm();
  c.antenna_gain_dbi = m.antenna_gain_dbi();
  return c;
}

void to_msg(const radio::PrsObservation& obs, uint32_t robot_id, msg::PrsObservation& out) {
  if (obs.res.size() > msg::MAX_PRS_RE)
    throw std::length_error("PRS resource of " + std::to_string(obs.res.size()) + " REs exceeds MAX_PRS_RE (" +
                            std::to_string(msg::MAX_PRS_RE) + ")");
  out.robot_id(robot_id);
  out.gnb_id(obs.gnb_id);
  out.header().stamp_ns(obs.stamp_ns);
  out.epoch(static_cast<uint64_t>(obs.epoch_index));
  out.slot(obs.slot);
  out.kind(obs.kind == radio::ObservationKind::Waveform ? msg::PRS_WAVEFORM : msg::PRS_MEASUREMENT);
  out.noise_per_re_dbm(obs.noise_per_re_dbm);
  out.toa_s(obs.toa_s);
  out.toa_sigma_s(obs.toa_sigma_s);
  out.csi_rssi_dbm(static_cast<float>(obs.rssi_dbm));
  auto& re = out.re();
  re.resize(obs.res.size());
  for (std::size_t i = 0; i < obs.res.size(); ++i) {
    re[i].re(obs.res[i].real());
    re[i].im(obs.res[i].imag());
  }
}

radio::PrsObservation from_msg(const msg::PrsObservation& m) {
  radio::PrsObservation o;
  o.gnb_id = m.gnb_id();
  o.epoch_index = static_cast<int64_t>(m.epoch());
  o.stamp_ns = m.header().stamp_ns();
  o.slot = m.slot();
  o.kind = m.kind() == msg::PRS_WAVEFORM ? radio::ObservationKind::Waveform : radio::ObservationKind::Measurement;
  o.noise_per_re_dbm = m.noise_per_re_dbm();
  o.toa_s = m.toa_s();
  o.toa_sigma_s = m.toa_sigma_s();
  o.rssi_dbm = static_cast<double>(m.csi_rssi_dbm());
  o.res.resize(m.re().size());
  for (std::size_t i = 0; i < m.re().size(); ++i) o.res[i] = {m.re()[i].re(), m.re()[i].im()};
  return o;
}

static_assert(radio::kMeasValid == msg::MEAS_VALID && radio::kMeasRangeValid == msg::MEAS_RANGE_VALID &&
                  radio::kMeasRssiValid == msg::MEAS_RSSI_VALID && radio::kMeasLowSnr == msg::MEAS_LOW_SNR &&
                  radio::kMeasNlos == msg::MEAS_NLOS && radio::kMeasPruCorrected == msg::MEAS_PRU_CORRECTED,
              "radio::MeasurementFlag must match the IDL's MEAS_* bits");

void to_msg(const radio::MeasurementEpoch& e, uint32_t robot_id, msg::UeMeasurements& out) {
  out.robot_id(robot_id);
  out.header().stamp_ns(e.stamp_ns);
  out.epoch(e.epoch);
  out.gnbs().clear();
  for (const auto& g : e.gnbs) {
    if (out.gnbs().size() >= msg::MAX_GNB) break;
    msg::GnbMeasurement m;
    m.gnb_id(g.gnb_id);
    m.range_m(g.range_m);
    m.range_sigma_m(g.range_sigma_m);
    m.rssi_dbm(g.rssi_dbm);
    m.snr_db(g.snr_db);
    m.range_crlb_m(g.range_crlb_m);
    m.flags(g.flags);
    m.reject_reason(g.reject_reason);
    m.first_path_rel_db(g.first_path_rel_db);
    m.strongest_delay_s(g.strongest_delay_s);
    m.rms_delay_spread_s(g.rms_delay_spread_s);
    m.cir_kurtosis(g.cir_kurtosis);
    m.nlos_score(g.nlos_score);
    m.pru_correction_m(g.pru_correction_m);
    out.gnbs().push_back(m);
  }
}

radio::MeasurementEpoch from_msg(const msg::UeMeasurements& m) {
  radio::MeasurementEpoch e;
  e.stamp_ns = m.header().stamp_ns();
  e.epoch = m.epoch();
  e.gnbs.reserve(m.gnbs().size());
  for (const auto& g : m.gnbs())
    e.gnbs.push_back({g.gnb_id(), g.range_m(), g.range_sigma_m(), g.rssi_dbm(), g.snr_db(), g.range_crlb_m(),
                      static_cast<uint32_t>(g.flags()), g.reject_reason(), g.first_path_rel_db(), g.strongest_delay_s(),
                      g.rms_delay_spread_s(), g.cir_kurtosis(), g.nlos_score(), g.pru_correction_m()});
  return e;
}

void to_msg(const radio::PruCorrections& c, msg::PruCorrections& out) {
  out.pru_id(c.pru_id);
  out.header().stamp_ns(c.stamp_ns);
  out.p_surveyed().x(c.p_surveyed.x());
  out.p_surveyed().y(c.p_surveyed.y());
  out.p_surveyed().z(c.p_surveyed.z());
  out.gnbs().clear();
  for (const auto& g : c.gnbs) {
    if (out.gnbs().size() >= msg::MAX_GNB) break;
    msg::GnbCorrection m;
    m.gnb_id(g.gnb_id);
    m.correction_m(g.correction_m);
    m.sigma_m(g.sigma_m);
    m.stamp_ns(g.stamp_ns);
    m.epochs_used(g.epochs_used);
    out.gnbs().push_back(m);
  }
}

radio::PruCorrections from_msg(const msg::PruCorrections& m) {
  radio::PruCorrections c;
  c.pru_id = m.pru_id();
  c.stamp_ns = m.header().stamp_ns();
  c.p_surveyed = Eigen::Vector3d(m.p_surveyed().x(), m.p_surveyed().y(), m.p_surveyed().z());
  for (const auto& g : m.gnbs())
    c.gnbs.push_back({g.gnb_id(), g.correction_m(), g.sigma_m(), g.stamp_ns(), g.epochs_used()});
  return c;
}

}  // namespace nr5g::radio_msg
