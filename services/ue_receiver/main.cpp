// ue_receiver: the paper's UEB. Learns the cells from nr5g/cell_info,
// assembles the per-gNB nr5g/prs observations of each epoch, estimates every
// ToA (range, σ from the bound, SNR, RSSI) and publishes them on
// nr5g/ue_measurements, then multilaterates and publishes nr5g/ue_fix.
// Bad input (NaN/inf, stale, duplicate, future, unknown gNB, < 3 usable
// gNBs) gives no fix, a counted reject in nr5g/status and a rate-limited log
// line - never a crash.
#include <cmath>
#include <map>

#include "nr5g/common/log.hpp"
#include "nr5g/common/shutdown.hpp"
#include "nr5g/dds/eigen_msg.hpp"
#include "nr5g/dds/input_guard.hpp"
#include "nr5g/dds/service.hpp"
#include "nr5g/dds/status.hpp"
#include "nr5g/pipeline/run_config.hpp"
#include "nr5g/radio/cell_guard.hpp"
#include "nr5g/radio_msg/convert.hpp"
#include "nr5g/ue_receiver/receiver_node.hpp"

namespace {

using nr5g::ue_receiver::RejectReason;

}  // namespace

int main(int argc, char** argv) {
  nr5g::dds::Service service("ue_receiver", "nr5g-sam ue_receiver: PRS ToA, ranges, RSSI and the 5G fix (UEB)");
  std::string follow;
  service.cli().add_option(
      "--follow", follow,
      "lockstep on one host: close the PRS epochs up to PROCESS's nr5g/progress (gnb_emulator) and report that "
      "progress, so an outage or the end of input holds no consumer; only where that progress cannot overtake "
      "the PRS samples (empty: off; a lossy or reordering link breaks it, docs/running.md)");

  return service.run(argc, argv, [&](const nr5g::Scenario& scenario) {
    const auto run = nr5g::pipeline::parse_run_config(scenario);  // every section, checked once
    nr5g::log::RateLimiter reject_log;

    nr5g::dds::Participant participant("ue_receiver", service.args().dds);
    nr5g::dds::StatusPublisher status(participant);
    auto meas_w = participant.writer<nr5g::msg::UeMeasurements>(nr5g::dds::topic::kUeMeasurements);
    auto fix_w = participant.writer<nr5g::msg::UeFix>(nr5g::dds::topic::kUeFix);
    if (!service.wait_for_readers(participant)) return nr5g::shutdown_requested() ? 0 : 4;
    status.set_state("running");

    // Lockstep progress: the newest epoch handled, or gnb_emulator's progress
    // once every epoch up to it is handled (an outage or the end of input
    // then holds no consumer). Never goes back.
    int64_t progress_ns = INT64_MIN;
    auto report_progress = [&](int64_t t) {
      if (t <= progress_ns) return;
      progress_ns = t;
      status.set_scenario_time(t);
    };
    nr5g::dds::EndpointCounters* prs_counters = nullptr;  // set by the first PRS callback
    nr5g::msg::UeMeasurements mm;
    nr5g::msg::UeFix f;
    nr5g::ue_receiver::ReceiverNode::Sink sink;
    sink.reject = [&](nr5g::ue_receiver::RejectKind kind, RejectReason why, const std::string& what) {
      auto* counters = kind == nr5g::ue_receiver::RejectKind::Fix ? &fix_w->counters() : prs_counters;
      if (counters) counters->count_reason(nr5g::ue_receiver::to_string(why));
      uint64_t suppressed = 0;
      if (reject_log.allow(suppressed))
        spdlog::warn("rejected {}: {} ({} similar suppressed)", what, nr5g::ue_receiver::to_string(why), suppressed);
    };
    // One epoch: its measurements, its fix, then the lockstep progress (a
    // consumer holding its IMU for them may go on to this stamp).
    sink.epoch = [&](const nr5g::ue_receiver::ReceiverEpoch& e) {
      nr5g::radio_msg::to_msg(e.measurements, scenario.robot_id, mm);
      meas_w->write(mm);
      if (e.has_fix()) {
        const auto& fix = e.result.fix;
        f.robot_id(scenario.robot_id);
        f.header().stamp_ns(e.stamp_ns);
        f.epoch(static_cast<uint64_t>(e.epoch_index));
        f.p_AinW(nr5g::dds::to_msg(fix.p_UinW));
        for (int i = 0; i < 9; ++i) f.cov()[static_cast<std::size_t>(i)] = fix.cov_p_m2(i / 3, i % 3);
        f.clock_bias_m(fix.clock_bias_m);
        f.clock_bias_sigma_m(std::sqrt(std::max(0.0, fix.clock_bias_var_m2)));
        f.n_gnbs(static_cast<uint32_t>(e.quality.n_used));
        f.residual_rms_m(e.quality.residual_rms_m);
        f.hdop(e.quality.hdop);
        f.heb_m(e.result.bound.heb_m);
        f.quality(nr5g::msg::FIX_OK);
        fix_w->write(f);
      }
      report_progress(e.stamp_ns);
    };
    sink.pru_refused = [&](nr5g::ue_receiver::PruRefusal why, const std::string& what) {
      uint64_t suppressed = 0;
      if (reject_log.allow(suppressed))
        spdlog::warn("refused {}: {} ({} similar suppressed)", what, nr5g::ue_receiver::to_string(why), suppressed);
    };
    nr5g::ue_receiver::ReceiverNode node(run.radio, run.rx, run.epoch_ns(), run.tdoa(), sink);

    // The cells come from nr5g/cell_info, as a real UE learns them; the
    // scenario's `cells:` belong to gnb_emulator.
    // Bounded stamps: one stream per known gNB (its PRS slots), so the
    // receiver's clock is what the gNBs agree on (docs/topics.md, "Stamp rules").
    nr5g::dds::InputGuard guard;
    std::map<uint32_t, nr5g::time::StampGuard::StreamId> prs_streams;
    // A known gNB moves only with a higher announcement version.
    nr5g::radio::CellGuard cell_guard;
    auto cell_r = participant.reader<nr5g::msg::CellInfo>(
        nr5g::dds::topic::kCellInfo, [&](const nr5g::msg::CellInfo& m, const nr5g::dds::ReceiveInfo& info) {
          const auto c = nr5g::radio_msg::from_msg(m);
          if (!nr5g::dds::admit_cell(cell_guard, c.gnb_id, c.p_GinW, m.version(), info.counters)) return;
          if (!node.cell(c, m.n_cells())) {
            info.reject("bad_prs_id");
            spdlog::error("nr5g/cell_info: REFUSED gNB {}: PRS n_ID {} outside 0..4095", c.gnb_id, c.n_id);
            return;
          }
          if (prs_streams.count(c.gnb_id) == 0)
            prs_streams[c.gnb_id] =
                guard.stream(std::string(nr5g::dds::topic::kPrs.name) + " gNB " + std::to_string(c.gnb_id));
          spdlog::info("cell {} learnt ({} known)", m.gnb_id(), node.cells().known());
        });
    // Subscribe to the PRS only once every announced cell is known, so that
    // no epoch is lost to "unknown gNB" at the start.
    if (!service.wait_until(participant, [&] { return node.cells().complete(); }) && !nr5g::shutdown_requested()) {
      std::lock_guard<std::mutex> lock(participant.callback_mutex());
      spdlog::warn("{} of {} announced cells known after {:.0f} s: going on with those", node.cells().known(),
                   node.cells().announced(), service.args().wait_timeout_s);
    }
    // A PRU's corrections (ue_receiver.pru_corrections.enabled; docs/radio.md, "The PRU").
    std::unique_ptr<nr5g::dds::Reader<nr5g::msg::PruCorrections>> pru_r;
    if (run.rx.pru.enabled)
      pru_r = participant.reader<nr5g::msg::PruCorrections>(
          nr5g::dds::topic::kPruCorrections,
          [&](const nr5g::msg::PruCorrections& m, const nr5g::dds::ReceiveInfo& info) {
            const auto before = node.pru_table().refusals();
            node.pru_corrections(nr5g::radio_msg::from_msg(m));
            uint64_t refused = 0;
            for (std::size_t i = 0; i < before.size(); ++i) refused += node.pru_table().refusals()[i] - before[i];
            if (refused && info.counters) info.counters->rejected.fetch_add(refused, std::memory_order_relaxed);
          });
    auto prs_r = participant.reader<nr5g::msg::PrsObservation>(
        nr5g::dds::topic::kPrs, [&](const nr5g::msg::PrsObservation& m, const nr5g::dds::ReceiveInfo& info) {
          prs_counters = info.counters;
          if (m.robot_id() != scenario.robot_id) return;
          // An unknown gNB has no stream: the receiver refuses it (unknown_gnb).
          if (const auto it = prs_streams.find(m.gnb_id());
              it != prs_streams.end() && !guard.admit(it->second, m.header().stamp_ns(), info.counters))
            return;
          node.prs(nr5g::radio_msg::from_msg(m));
        });
    // --follow: gnb_emulator reports a stamp once every epoch up to it is
    // written: the epochs it closes are handed out now, complete or not, and
    // the progress goes to the newest of them. Epoch stamps only: a consumer
    // releases IMU between two epochs only once the later one is out, as
    // without this, so the order its inputs meet in does not change.
    std::unique_ptr<nr5g::dds::Reader<nr5g::msg::Progress>> gnb_progress_r;
    if (!follow.empty())
      gnb_progress_r = nr5g::dds::progress_reader(participant, follow, [&](nr5g::time::Ns t) {
        if (t < 0) return;
        const int64_t k = t / node.epoch_period_ns();
        node.close_through(k);
        report_progress(k * node.epoch_period_ns());
      });
    status.ready();  // every reader is up: a lockstep robot_sim may start
    while (!nr5g::wait_for_shutdown(std::chrono::milliseconds(500))) {
    }
    {
      std::lock_guard<std::mutex> lock(participant.callback_mutex());
      node.flush();
    }
    gnb_progress_r.reset();
    prs_r.reset();
    pru_r.reset();
    cell_r.reset();
    status.set_state("stopping");
    const bool acked = meas_w->flush(5.0) && fix_w->flush(5.0);
    std::string rejects;
    const auto& counts = node.receiver().rejects();
    for (std::size_t i = 1; i < counts.size(); ++i)
      if (counts[i])
        rejects += fmt::format(" {}={}", nr5g::ue_receiver::to_string(static_cast<RejectReason>(i)), counts[i]);
    spdlog::info("{} epochs, {} fixes; rejects:{}; stamps refused: {}{}", node.epochs(), node.fixes(),
                 rejects.empty() ? " none" : rejects, guard.summary(),
                 acked ? "" : " (some readers did not acknowledge everything)");
    if (run.rx.pru.enabled) spdlog::info("{} ranges PRU-corrected", node.pru_table().applied());
    return 0;
  });
}
