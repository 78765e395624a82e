// Harness rem_mapper: the shell's handlers (services/rem_mapper/main.cpp,
// real time: no hold). The cells come from hostile nr5g/cell_info through
// CellGuard into a CellTable until it is complete (the shell waits for
// that, then builds the grid from them); then nr5g/localization,
// nr5g/ue_measurements and, with the paper profile's tracker, nr5g/imu and
// nr5g/wheel_odom go through the InputGuard streams into RemNode; at the end
// the map is serialised and every dirty tile read (the 3 Hz publication).
// The input's length (odd/even) picks the profile. Invariants: every RSSI pose finite with a
// finite covariance; the grid of a complete cell table stays bounded.
#include "fuzz_run.hpp"
#include "nr5g/dds/eigen_msg.hpp"
#include "nr5g/dds/input_guard.hpp"
#include "nr5g/nav_msg/convert.hpp"
#include "nr5g/radio/cell_guard.hpp"
#include "nr5g/radio_msg/convert.hpp"
#include "nr5g/rem_mapper/rem_node.hpp"

#include <optional>

NR5G_FUZZ_TARGET(rem_mapper) {
  using namespace nr5g;
  const auto& run = fuzz::run_config("smoke", (size & 1) ? "paper" : "default");
  const uint32_t robot = run.scenario.robot_id;
  radio::CellTable cells;
  radio::CellGuard cell_guard;
  std::optional<rem_mapper::RemNode> node;
  dds::InputGuard guard;
  const auto loc_s = guard.stream("nr5g/localization");
  const auto meas_s = guard.stream("nr5g/ue_measurements");
  const auto imu_s = guard.stream("nr5g/imu");
  const auto odom_s = guard.stream("nr5g/wheel_odom");
  rem_mapper::RemNode::Sink sink;
  sink.rssi_pose = [](const rem_mapper::RssiFix& f) {
    NR5G_FUZZ_REQUIRE(fuzz::finite(f.p_BinW) && fuzz::finite(f.cov));
  };
  fuzz::Bus bus;
  bus.cell_info = [&](const msg::CellInfo& m) {
    if (node) return;  // the grid is fixed once the table is complete
    const auto c = radio_msg::from_msg(m);
    if (dds::admit_cell(cell_guard, c.gnb_id, c.p_GinW, m.version(), nullptr)) cells.learn(c, m.n_cells());
    if (!cells.complete()) return;
    try {
      node.emplace(run.rem, run.radio, cells.list(), run.ekf, run.scenario.p_AinB, run.scenario.seed, 0, sink);
    } catch (const std::exception&) {
      // A cell table the map cannot be built on is refused with an error
      // (the shell exits naming it): not a crash.
      node.reset();
      cells = radio::CellTable();
      return;
    }
    const auto g = node->mapper().map().grid();
    NR5G_FUZZ_REQUIRE(static_cast<uint64_t>(g.width) * g.height <= 100'000'000ull);
  };
  bus.poses = [&](const msg::PoseEstimateBatch& b) {
    if (!node) return;
    for (const auto& m : b.samples())
      if (m.robot_id() == robot && guard.admit(loc_s, m.header().stamp_ns(), nullptr))
        node->localization(m.header().stamp_ns(), dds::to_eigen(m.p_BinW()), dds::to_eigen(m.q_BtoW()));
  };
  bus.measurements = [&](const msg::UeMeasurements& m) {
    if (!node || m.robot_id() != robot || !guard.admit(meas_s, m.header().stamp_ns(), nullptr)) return;
    node->measurements(radio_msg::from_msg(m));
  };
  bus.imu = [&](const msg::ImuBatch& b) {
    if (!node || !node->tracks()) return;
    for (const auto& m : b.samples())
      if (m.robot_id() == robot && guard.admit(imu_s, m.header().stamp_ns(), nullptr)) node->imu(nav_msg::from_msg(m));
  };
  bus.odom = [&](const msg::WheelOdomBatch& b) {
    if (!node || !node->tracks()) return;
    for (const auto& m : b.samples())
      if (m.robot_id() == robot && guard.admit(odom_s, m.header().stamp_ns(), nullptr))
        node->odom(nav_msg::from_msg(m));
  };
  fuzz::play(data, size, bus);
  if (!node) return 0;
  node->drain();
  auto& map = node->mapper().map();
  for (const auto& [gnb, index] : map.take_dirty_tiles()) (void)map.tile(gnb, index);
  (void)map.serialize();
  return 0;
}
