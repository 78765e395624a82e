// pru: a positioning reference unit (3GPP Rel-18; docs/radio.md, "The PRU").
// A receiver at a surveyed point: learns the cells from nr5g/cell_info,
// measures its own PRS (nr5g/prs under the PRU's id, pru.id) with the
// ue_receiver core, and publishes per-gNB differential corrections on
// nr5g/pru_corrections (latched: a late ue_receiver gets the newest set).
// Bad input (unknown gNB, NaN, stale) is counted in nr5g/status and logged
// rate-limited, never a crash.
#include "nr5g/common/log.hpp"
#include "nr5g/common/shutdown.hpp"
#include "nr5g/dds/service.hpp"
#include "nr5g/dds/status.hpp"
#include "nr5g/pipeline/run_config.hpp"
#include "nr5g/pru/pru_node.hpp"
#include "nr5g/radio_msg/convert.hpp"

int main(int argc, char** argv) {
  nr5g::dds::Service service("pru", "nr5g-sam pru: a positioning reference unit's per-gNB corrections");
  std::string follow;
  service.cli().add_option("--follow", follow,
                           "close the PRU's PRS epochs up to PROCESS's nr5g/progress (gnb_emulator), so an outage "
                           "holds no epoch (empty: off; docs/running.md)");

  return service.run(argc, argv, [&](const nr5g::Scenario& scenario) {
    const auto run = nr5g::pipeline::parse_run_config(scenario);  // every section, checked once
    nr5g::dds::Participant participant("pru", service.args().dds);
    nr5g::dds::StatusPublisher status(participant);
    if (!run.pru.enabled) {
      // The stacks list pru always (and robot_sim starts with it): here it
      // has nothing to do but say it is ready and wait for the stop.
      spdlog::info("{}: the scenario deploys no PRU (pru.enabled false): idle", scenario.name);
      status.set_state("idle", "no PRU in this scenario");
      status.ready();
      while (!nr5g::wait_for_shutdown(std::chrono::milliseconds(500))) {
      }
      return 0;
    }
    nr5g::log::RateLimiter reject_log;

    auto corr_w = participant.writer<nr5g::msg::PruCorrections>(nr5g::dds::topic::kPruCorrections);
    if (!service.wait_for_readers(participant)) return nr5g::shutdown_requested() ? 0 : 4;
    status.set_state("running");

    nr5g::dds::EndpointCounters* prs_counters = nullptr;
    nr5g::msg::PruCorrections m;
    nr5g::pru::PruNode::Sink sink;
    sink.reject = [&](nr5g::pru::PruReject why, const std::string& what) {
      if (prs_counters) prs_counters->rejected.fetch_add(1, std::memory_order_relaxed);
      uint64_t suppressed = 0;
      if (reject_log.allow(suppressed))
        spdlog::warn("unused {}: {} ({} similar suppressed)", what, nr5g::pru::to_string(why), suppressed);
    };
    sink.epoch = [&](const nr5g::pru::PruEpochResult& r) {
      nr5g::radio_msg::to_msg(r.corrections, m);
      corr_w->write(m);
      status.set_scenario_time(r.stamp_ns);
    };
    nr5g::pru::PruNode node(run.radio, run.rx, run.pru, run.epoch_ns(), sink);

    auto cell_r = participant.reader<nr5g::msg::CellInfo>(
        nr5g::dds::topic::kCellInfo, [&](const nr5g::msg::CellInfo& c, const nr5g::dds::ReceiveInfo& info) {
          if (!node.cell(nr5g::radio_msg::from_msg(c), c.n_cells())) info.reject("bad_prs_id");
        });
    if (!service.wait_until(participant, [&] { return node.cells().complete(); }) && !nr5g::shutdown_requested()) {
      std::lock_guard<std::mutex> lock(participant.callback_mutex());
      spdlog::warn("{} of {} announced cells known: going on with those", node.cells().known(),
                   node.cells().announced());
    }
    auto prs_r = participant.reader<nr5g::msg::PrsObservation>(
        nr5g::dds::topic::kPrs, [&](const nr5g::msg::PrsObservation& p, const nr5g::dds::ReceiveInfo& info) {
          prs_counters = info.counters;
          if (p.robot_id() == run.pru.id) node.prs(nr5g::radio_msg::from_msg(p));  // the robot's PRS: not ours
        });
    std::unique_ptr<nr5g::dds::Reader<nr5g::msg::Progress>> gnb_progress_r;
    if (!follow.empty())
      gnb_progress_r = nr5g::dds::progress_reader(participant, follow, [&](nr5g::time::Ns t) {
        if (t >= 0) node.close_through(t / run.epoch_ns());
      });
    spdlog::info("PRU {} at surveyed ({:.2f}, {:.2f}, {:.2f}) m, every {} PRS epochs", run.pru.id,
                 run.pru.surveyed_position_m.x(), run.pru.surveyed_position_m.y(), run.pru.surveyed_position_m.z(),
                 run.pru.every_n_epochs);
    status.ready();
    while (!nr5g::wait_for_shutdown(std::chrono::milliseconds(500))) {
    }
    {
      std::lock_guard<std::mutex> lock(participant.callback_mutex());
      node.flush();
    }
    gnb_progress_r.reset();
    prs_r.reset();
    cell_r.reset();
    status.set_state("stopping");
    const bool acked = corr_w->flush(5.0);
    std::string rejects;
    const auto& counts = node.corrector().rejects();
    for (std::size_t i = 1; i < counts.size(); ++i)
      if (counts[i])
        rejects += fmt::format(" {}={}", nr5g::pru::to_string(static_cast<nr5g::pru::PruReject>(i)), counts[i]);
    spdlog::info("{} PRU epochs, {} updates; unused ranges:{}{}", node.epochs(), node.updates(),
                 rejects.empty() ? " none" : rejects, acked ? "" : " (some readers did not acknowledge everything)");
    return 0;
  });
}
