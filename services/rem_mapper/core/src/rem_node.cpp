#include "nr5g/rem_mapper/rem_node.hpp"

namespace nr5g::rem_mapper {

RemNode::RemNode(const RemConfig& cfg, const radio::RadioConfig& radio, const std::vector<radio::CellConfig>& cells,
                 const nav::EkfConfig& ekf, const Eigen::Vector3d& p_AinB, uint64_t seed, time::Ns tracker_hold_ns,
                 Sink sink)
    : mapper_(cfg, radio, cells, ekf, p_AinB, seed), clocks_(tracker_hold_ns), sink_(std::move(sink)) {}

void RemNode::feed(const Clock& c) {
  if (const auto* i = std::get_if<nav::ImuSample>(&c))
    mapper_.add_imu(*i);
  else
    mapper_.add_odom(std::get<nav::OdomSample>(c));
}

void RemNode::imu(const nav::ImuSample& s) {
  clocks_.push(s.stamp_ns, s, 0);
  if (!clocks_.enabled()) clocks_.release([&](const Clock& c) { feed(c); });
}

void RemNode::odom(const nav::OdomSample& s) {
  clocks_.push(s.stamp_ns, s, 1);  // after IMU of the same stamp
  if (!clocks_.enabled()) clocks_.release([&](const Clock& c) { feed(c); });
}

bool RemNode::measurements(const radio::MeasurementEpoch& m) {
  clocks_.set_watermark(m.stamp_ns);
  clocks_.release([&](const Clock& c) { feed(c); });
  RssiEpoch e;
  e.stamp_ns = m.stamp_ns;
  for (const auto& g : m.gnbs)
    if (g.flags & radio::kMeasRssiValid) e.rss.push_back({g.gnb_id, g.rssi_dbm});
  auto refused = [&] {
    const auto& c = mapper_.counters();
    return c.not_finite + c.out_of_range + c.unknown_gnb + c.outside_area;
  };
  const uint64_t refused_before = refused();
  const auto fix = mapper_.add_epoch(e);
  if (fix && fix->ok) {
    ++poses_;
    if (sink_.rssi_pose) sink_.rssi_pose(*fix);
  }
  return refused() == refused_before;
}

void RemNode::drain() {
  clocks_.drain([&](const Clock& c) { feed(c); });
}

}  // namespace nr5g::rem_mapper
