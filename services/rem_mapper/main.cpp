// rem_mapper: the paper's BEB. Learns the cells from nr5g/cell_info, places
// every epoch's RSSI vector (nr5g/ue_measurements) at the FEB's pose
// (nr5g/localization) in one REM layer per gNB, solves an RSSI position in
// the R_s disc around that pose (nr5g/rssi_pose: `default` every epoch,
// `paper` the GA + EKF at 3 Hz), and publishes the changed map tiles on
// nr5g/radio_map at 3 Hz (reliable, transient-local: a late joiner gets the
// last version of every tile). The map is persisted atomically after every
// publication cycle and reloaded at start, so a restarted mapper loses
// nothing it had mapped. At the end the REMs are exported as CSV.
// Design: docs/rem_mapper.md; the core is DDS-free (core/).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "nr5g/common/hold_service.hpp"
#include "nr5g/common/log.hpp"
#include "nr5g/common/shutdown.hpp"
#include "nr5g/dds/eigen_msg.hpp"
#include "nr5g/dds/input_guard.hpp"
#include "nr5g/dds/service.hpp"
#include "nr5g/dds/status.hpp"
#include "nr5g/nav_msg/convert.hpp"
#include "nr5g/pipeline/run_config.hpp"
#include "nr5g/radio/cell_guard.hpp"
#include "nr5g/radio_msg/convert.hpp"
#include "nr5g/rem_mapper/rem_node.hpp"

namespace {

namespace rm = nr5g::rem_mapper;
using nr5g::dds::to_eigen;

void fill_tile(const rm::GridSpec& g, const rm::TileView& t, uint64_t version, uint32_t robot_id, int64_t stamp_ns,
               nr5g::msg::RadioMapTile& m) {
  m.robot_id(robot_id);
  m.layer(t.layer_gnb_id);
  m.tile_index(t.tile_index);
  m.header().stamp_ns(stamp_ns);
  m.map_version(static_cast<uint32_t>(version));
  m.origin_x_m(g.origin_x_m);
  m.origin_y_m(g.origin_y_m);
  m.resolution_m(g.resolution_m);
  m.grid_width(g.width);
  m.grid_height(g.height);
  m.tile_x0(t.x0);
  m.tile_y0(t.y0);
  m.tile_width(t.width);
  m.tile_height(t.height);
  m.mean_dbm(t.mean_dbm);
  m.var_db2(t.var_db2);
  m.count(t.count);
}

}  // namespace

int main(int argc, char** argv) {
  nr5g::dds::Service service("rem_mapper", "nr5g-sam rem_mapper: radio environment maps and RSSI positioning (BEB)");
  std::string out, map_path;
  double hold_s = 0.0;
  service.cli()
      .add_option("--hold", hold_s,
                  "lockstep: hold each 5G epoch until factor_graph's progress has got to its stamp (its "
                  "localization is there: the FEB pose is interpolated, never missing or stale), at most this much "
                  "scenario time; 0 = at once (real time)")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  service.cli().add_option("--out,-o", out,
                           "run directory: export the REMs to <out>/<scenario>/<profile>/rem/ at the end");
  service.cli().add_option(
      "--map", map_path,
      "persisted map file, reloaded at start and rewritten atomically after every publication "
      "(default with --out: <out>/<scenario>/<profile>/rem/radio_map.rem; 'none': no persistence)");

  return service.run(argc, argv, [&](const nr5g::Scenario& scenario) {
    const auto run = nr5g::pipeline::parse_run_config(scenario);  // every section, checked once
    const auto& radio = run.radio;
    const rm::RemConfig& cfg = run.rem;
    const auto& ekf_cfg = run.ekf;
    const std::string rem_dir = out.empty() ? "" : out + "/" + scenario.name + "/" + scenario.profile + "/rem";
    if (map_path.empty() && !rem_dir.empty()) map_path = rem_dir + "/radio_map.rem";
    if (map_path == "none") map_path.clear();

    nr5g::dds::Participant participant("rem_mapper", service.args().dds);
    // Held: the progress is the epochs answered (RSSI pose written),
    // reported at every change: a factor_graph with --hold-rssi waits for it.
    nr5g::dds::StatusPublisher status(participant, 1.0, hold_s > 0 ? 0.0 : 0.05);
    auto pose_w = participant.writer<nr5g::msg::RssiPose>(nr5g::dds::topic::kRssiPose);
    auto map_w = participant.writer<nr5g::msg::RadioMapTile>(nr5g::dds::topic::kRadioMap);
    if (!service.wait_for_readers(participant)) return nr5g::shutdown_requested() ? 0 : 4;

    // Cells first (as ue_receiver): the grid and the prior depend on them.
    nr5g::radio::CellTable cells;
    nr5g::radio::CellGuard cell_guard;  // a known gNB moves only with a higher announcement version
    auto cell_r = participant.reader<nr5g::msg::CellInfo>(
        nr5g::dds::topic::kCellInfo, [&](const nr5g::msg::CellInfo& m, const nr5g::dds::ReceiveInfo& info) {
          const auto c = nr5g::radio_msg::from_msg(m);
          if (nr5g::dds::admit_cell(cell_guard, c.gnb_id, c.p_GinW, m.version(), info.counters))
            cells.learn(c, m.n_cells());
        });
    status.set_state("waiting", "waiting for nr5g/cell_info");
    if (!service.wait_until(participant, [&] { return cells.complete(); })) {
      if (nr5g::shutdown_requested()) return 0;
      std::lock_guard<std::mutex> lock(participant.callback_mutex());
      spdlog::error("no complete nr5g/cell_info after {:.0f} s ({} of {} cells): cannot build the map",
                    service.args().wait_timeout_s, cells.known(), cells.announced());
      return 4;
    }
    cell_r.reset();  // the grid is fixed from here on
    const std::vector<nr5g::radio::CellConfig> cell_list = cells.list();

    nr5g::msg::RssiPose pose_msg;
    rm::RemNode::Sink sink;
    sink.rssi_pose = [&](const rm::RssiFix& fix) {
      pose_msg.robot_id(scenario.robot_id);
      pose_msg.header().stamp_ns(fix.stamp_ns);
      pose_msg.p_BinW(nr5g::dds::to_msg(fix.p_BinW));
      for (int i = 0; i < 9; ++i) pose_msg.cov()[static_cast<std::size_t>(i)] = fix.cov(i / 3, i % 3);
      pose_msg.fitness_db(fix.fitness_db);
      pose_msg.n_gnbs(fix.n_gnbs);
      pose_w->write(pose_msg);
    };
    // The paper's tracker: its IMU and odometry held up to each epoch's
    // stamp before the epoch (lockstep), or in as they come (real time).
    rm::RemNode node(cfg, radio, cell_list, ekf_cfg, scenario.p_AinB, scenario.seed, nr5g::time::from_sec(hold_s),
                     sink);
    rm::RemMapper& mapper = node.mapper();
    const rm::GridSpec grid = mapper.map().grid();
    spdlog::info("{} REM layers of {}x{} cells at {} m ({} tiles each), {} interpolation, {} RSSI solver",
                 cell_list.size(), grid.width, grid.height, grid.resolution_m, grid.n_tiles(),
                 rm::to_string(cfg.interpolator), node.tracks() ? "GA + EKF (paper)" : "disc posterior (default)");
    if (!map_path.empty() && std::filesystem::exists(map_path)) {
      std::string error;
      if (!mapper.map().load(map_path, &error)) {
        // Never overwrite a map we could not read: the user decides.
        spdlog::critical("cannot reload the persisted map {}: {} (move it away to start a new map)", map_path, error);
        return 2;
      }
      spdlog::info("reloaded {}: {} measured cells, version {}", map_path, mapper.map().measured_cells(),
                   mapper.map().version());
    }

    // Publication: the changed tiles at publish_hz (at start: all of them),
    // from this thread, never from a 200 Hz callback.
    nr5g::msg::RadioMapTile tile_msg;
    std::atomic<int64_t> last_epoch_ns{0};
    uint64_t tiles_sent = 0, saved_version = mapper.map().version();
    auto publish = [&]() {
      std::vector<rm::TileView> views;
      uint64_t version = 0;
      std::string save_error, bytes;
      {
        std::lock_guard<std::mutex> lock(participant.callback_mutex());
        // Tiles stay dirty while nobody listens (building a kriged tile costs
        // milliseconds): the first reader gets every tile changed since the
        // last publication, and the writer's transient-local history the rest.
        std::vector<std::pair<uint32_t, uint32_t>> keys;
        if (map_w->matched() > 0) keys = mapper.map().take_dirty_tiles();
        views.reserve(keys.size());
        for (const auto& [gnb, index] : keys) views.push_back(mapper.map().tile(gnb, index));
        version = mapper.map().version();
        if (!map_path.empty() && version != saved_version) bytes = mapper.map().serialize();
      }
      // Written and synced outside the callback lock: an fsync on a busy
      // disk took seconds, and the lockstep inputs (factor_graph's progress)
      // waited behind it until the stall rule let everything through.
      if (!bytes.empty()) {
        if (rm::write_map_file(map_path, bytes, &save_error))
          saved_version = version;
        else
          spdlog::error("cannot save the map to {}: {}", map_path, save_error);
      }
      // Written outside the callback lock: the 200 Hz inputs never wait for the map.
      for (const auto& v : views) {
        fill_tile(grid, v, version, scenario.robot_id, last_epoch_ns.load(), tile_msg);
        if (map_w->write(tile_msg)) ++tiles_sent;
      }
    };
    if (!map_path.empty()) std::filesystem::create_directories(std::filesystem::path(map_path).parent_path());
    publish();  // construction and reload leave every tile dirty
    status.set_state("running");

    // Bounded stamps on every input, before the hold (docs/topics.md, "Stamp rules").
    nr5g::dds::InputGuard guard;
    const auto loc_s = guard.stream(nr5g::dds::topic::kLocalization.name);
    const auto meas_s = guard.stream(nr5g::dds::topic::kUeMeasurements.name);
    const auto imu_s = guard.stream(nr5g::dds::topic::kImu.name);
    const auto odom_s = guard.stream(nr5g::dds::topic::kWheelOdom.name);
    nr5g::dds::EndpointCounters* meas_counters = nullptr;  // set by the first epoch
    // One 5G epoch: its RSSI vector into the map and the RSSI pose. A
    // sample the map refused marks the epoch rejected.
    auto on_epoch = [&](const nr5g::msg::UeMeasurements& m, const nr5g::dds::ReceiveInfo* info) {
      if (!node.measurements(nr5g::radio_msg::from_msg(m))) {
        if (info)
          info->reject("map_refused");
        else
          meas_counters->count_reason("map_refused");
      }
      if (m.header().stamp_ns() > last_epoch_ns.load()) last_epoch_ns = m.header().stamp_ns();
    };
    // Lockstep: an epoch waits until factor_graph has taken its IMU up to
    // the epoch's stamp (its progress comes after its localization). The
    // progress reported is the epochs answered: all up to just before the
    // oldest held one, or, none held, up to ue_receiver's progress (it has
    // sent every epoch up to there).
    nr5g::time::HoldQueue<nr5g::msg::UeMeasurements> hold(nr5g::time::from_sec(hold_s));
    hold.set_stall(nr5g::time::from_sec(nr5g::time::kHoldStallS));  // factor_graph gone: as robot_sim's --stall
    auto epoch_in_order = [&](const nr5g::msg::UeMeasurements& m) { on_epoch(m, nullptr); };
    nr5g::time::Ns receiver_ns = INT64_MIN;
    auto release = [&] {
      hold.release(epoch_in_order);
      status.set_scenario_time(hold.released_through(receiver_ns));
    };
    auto loc_r = participant.batch_reader<nr5g::msg::PoseEstimateBatch>(
        nr5g::dds::topic::kLocalization, [&](const nr5g::msg::PoseEstimate& m, const nr5g::dds::ReceiveInfo& info) {
          if (m.robot_id() != scenario.robot_id || !guard.admit(loc_s, m.header().stamp_ns(), info.counters)) return;
          node.localization(m.header().stamp_ns(), to_eigen(m.p_BinW()), to_eigen(m.q_BtoW()));
        });
    std::unique_ptr<nr5g::dds::Reader<nr5g::msg::Progress>> feb_progress_r, rx_progress_r;
    if (hold.enabled()) {
      feb_progress_r = nr5g::dds::hold_for(participant, "factor_graph", hold, release);
      rx_progress_r = nr5g::dds::progress_reader(participant, "ue_receiver", [&](nr5g::time::Ns t) {
        receiver_ns = std::max(receiver_ns, t);
        release();
      });
    }
    auto meas_r = participant.reader<nr5g::msg::UeMeasurements>(
        nr5g::dds::topic::kUeMeasurements, [&](const nr5g::msg::UeMeasurements& m, const nr5g::dds::ReceiveInfo& info) {
          if (m.robot_id() != scenario.robot_id) return;
          meas_counters = info.counters;
          if (!guard.admit(meas_s, m.header().stamp_ns(), info.counters)) return;
          if (!hold.enabled()) {
            on_epoch(m, &info);
            status.set_scenario_time(m.header().stamp_ns());  // answered: lockstep progress
            return;
          }
          hold.push(m.header().stamp_ns(), m);
          release();
        });
    // The paper's BEB smooths the GA fixes with the UEB's EKF (IMU + odometry).
    std::unique_ptr<nr5g::dds::Reader<nr5g::msg::ImuBatch>> imu_r;
    std::unique_ptr<nr5g::dds::Reader<nr5g::msg::WheelOdomBatch>> odom_r;
    if (node.tracks()) {
      imu_r = participant.batch_reader<nr5g::msg::ImuBatch>(
          nr5g::dds::topic::kImu, [&](const nr5g::msg::Imu& m, const nr5g::dds::ReceiveInfo& info) {
            if (m.robot_id() == scenario.robot_id && guard.admit(imu_s, m.header().stamp_ns(), info.counters))
              node.imu(nr5g::nav_msg::from_msg(m));
          });
      odom_r = participant.batch_reader<nr5g::msg::WheelOdomBatch>(
          nr5g::dds::topic::kWheelOdom, [&](const nr5g::msg::WheelOdom& m, const nr5g::dds::ReceiveInfo& info) {
            if (m.robot_id() == scenario.robot_id && guard.admit(odom_s, m.header().stamp_ns(), info.counters))
              node.odom(nr5g::nav_msg::from_msg(m));
          });
    }

    // The map's own refusals (per RSSI value) and epochs without a pose, in
    // nr5g/status by reason on nr5g/ue_measurements, next to the guard's.
    auto* meas_c = &meas_r->counters();
    const auto refresh = status.refresh_while([&] {
      std::lock_guard<std::mutex> lock(participant.callback_mutex());
      const auto& c = mapper.counters();
      meas_c->set_reason("rssi_not_finite", c.not_finite);
      meas_c->set_reason("rssi_out_of_range", c.out_of_range);
      meas_c->set_reason("rssi_unknown_gnb", c.unknown_gnb);
      meas_c->set_reason("outside_area", c.outside_area);
      meas_c->set_reason("no_pose", c.no_pose);
      meas_c->set_reason("solve_failed", c.solve_failures);
    });
    const auto period = std::chrono::duration<double>(1.0 / std::max(0.1, cfg.publish_hz));
    status.ready();  // every reader is up: a lockstep robot_sim may start
    while (!nr5g::wait_for_shutdown(std::chrono::duration_cast<std::chrono::milliseconds>(period))) {
      nr5g::time::tick_hold(hold, participant.callback_mutex(), "factor_graph", release, [&] {
        return fmt::format("ue_receiver's progress {:.3f} s, reported {:.3f} s", nr5g::time::to_sec(receiver_ns),
                           nr5g::time::to_sec(hold.released_through(receiver_ns)));
      });
      publish();
    }
    meas_r.reset();
    loc_r.reset();
    feb_progress_r.reset();
    rx_progress_r.reset();
    imu_r.reset();
    odom_r.reset();
    {
      std::lock_guard<std::mutex> lock(participant.callback_mutex());
      hold.drain(epoch_in_order);  // end of input
      node.drain();
      nr5g::time::log_hold_account(hold, "epochs", "factor_graph");
    }
    status.set_state("stopping");
    publish();
    const bool acked = pose_w->flush(5.0) && map_w->flush(5.0);
    std::lock_guard<std::mutex> lock(participant.callback_mutex());
    if (!rem_dir.empty()) {
      std::string error;
      if (!rm::write_rem_exports(mapper.map(), rem_dir, &error)) spdlog::error("cannot export the REMs: {}", error);
    }
    spdlog::info("{} RSSI poses, {} map tiles published, {} measured cells; {}; stamps refused: {}{}", node.poses(),
                 tiles_sent, mapper.map().measured_cells(), mapper.counters().summary(), guard.summary(),
                 acked ? "" : " (some readers did not acknowledge everything)");
    return 0;
  });
}
