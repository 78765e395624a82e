// ue_receiver: the paper's UEB. Learns the cells from nr5g/cell_info,
// assembles the per-gNB nr5g/prs observations of each epoch, estimates every
// ToA (range, σ from the bound, SNR, RSSI) and publishes them on
// nr5g/ue_measurements, then multilaterates and publishes nr5g/ue_fix.
// Bad input (NaN/inf, stale, duplicate, future, unknown gNB, < 3 usable
// gNBs) gives no fix, a counted reject in nr5g/status and a rate-limited log
// line - never a crash.
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <thread>

#include "nr5g/common/log.hpp"
#include "nr5g/common/shutdown.hpp"
#include "nr5g/dds/eigen_msg.hpp"
#include "nr5g/dds/service.hpp"
#include "nr5g/dds/status.hpp"
#include "nr5g/radio_msg/convert.hpp"
#include "nr5g/ue_receiver/epoch_assembler.hpp"
#include "nr5g/ue_receiver/fix_quality.hpp"
#include "nr5g/ue_receiver/ue_receiver.hpp"
#include "nr5g/pipeline/run_config.hpp"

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
    const auto& radio = run.radio;
    const auto& cfg = run.rx;
    // The cells come from nr5g/cell_info, as a real UE learns them; the
    // scenario's `cells:` belong to gnb_emulator.
    const bool tdoa = run.tdoa();
    const int64_t period_ns = run.epoch_ns();
    nr5g::ue_receiver::UeReceiver receiver(radio, {}, cfg);
    nr5g::ue_receiver::EpochAssembler assembler(0);
    std::map<uint32_t, nr5g::radio::CellConfig> cells;
    std::vector<nr5g::radio::CellConfig> cell_list;
    std::atomic<uint32_t> announced{0};
    int64_t clock_ns = -1;  // latest accepted epoch: the receiver's notion of now
    nr5g::log::RateLimiter reject_log;
    uint64_t fixes = 0, epochs = 0;

    nr5g::dds::Participant participant("ue_receiver", service.args().dds);
    nr5g::dds::StatusPublisher status(participant);
    auto meas_w = participant.writer<nr5g::msg::UeMeasurements>(nr5g::dds::topic::kUeMeasurements);
    auto fix_w = participant.writer<nr5g::msg::UeFix>(nr5g::dds::topic::kUeFix);
    if (!service.wait_for_readers(participant)) return nr5g::shutdown_requested() ? 0 : 4;
    status.set_state("running");

    nr5g::dds::EndpointCounters* prs_counters = nullptr;  // set by the first PRS callback
    auto log_reject = [&](RejectReason why, const std::string& what) {
      uint64_t suppressed = 0;
      if (reject_log.allow(suppressed))
        spdlog::warn("rejected {}: {} ({} similar suppressed)", what, nr5g::ue_receiver::to_string(why), suppressed);
    };

    // Lockstep progress: the newest epoch handled, or gnb_emulator's progress
    // once every epoch up to it is handled (an outage or the end of input
    // then holds no consumer). Never goes back.
    int64_t progress_ns = INT64_MIN;
    std::function<void(int64_t)> report_progress = [&](int64_t t) {
      if (t <= progress_ns) return;
      progress_ns = t;
      status.set_scenario_time(t);
    };
    auto process = [&](const std::vector<nr5g::radio::PrsObservation>& obs) {
      const int64_t epoch_stamp = obs.front().epoch_index * period_ns;
      // The receiver's clock is network time as the PRS stream tells it: an
      // epoch heard from at least min_gnbs gNBs is consistent evidence of the
      // time (it also resynchronises after an outage); a partial epoch must
      // fit the clock, or its samples are stale / future.
      std::set<uint32_t> heard;
      for (const auto& o : obs) heard.insert(o.gnb_id);
      int64_t now = clock_ns < 0 ? epoch_stamp : clock_ns + period_ns;
      if (static_cast<int>(heard.size()) >= cfg.min_gnbs) now = std::max(now, epoch_stamp);
      const auto result = receiver.process_epoch(obs, now, epoch_stamp);
      for (const auto& r : result.ranges)
        if (r.reason == RejectReason::None) clock_ns = std::max(clock_ns, epoch_stamp);
      ++epochs;
      // Lockstep progress once this epoch's outputs are written (a consumer
      // holding its IMU for them may go on to this stamp).
      struct Progress {
        std::function<void(int64_t)> report;
        int64_t t;
        ~Progress() { report(t); }
      } progress{report_progress, epoch_stamp};
      nr5g::msg::UeMeasurements mm;
      mm.robot_id(scenario.robot_id);
      mm.header().stamp_ns(epoch_stamp);
      mm.epoch(static_cast<uint64_t>(obs.front().epoch_index));
      for (const auto& r : result.ranges) {
        if (r.reason != RejectReason::None) {
          if (prs_counters) prs_counters->rejected.fetch_add(1, std::memory_order_relaxed);
          log_reject(r.reason, "PRS of gNB " + std::to_string(r.gnb_id));
          if (r.reason == RejectReason::UnknownGnb || r.reason == RejectReason::NonFinite) continue;
        }
        nr5g::msg::GnbMeasurement g;
        g.gnb_id(r.gnb_id);
        g.range_m(r.range_m);
        g.range_sigma_m(r.sigma_m);
        g.rssi_dbm(r.rssi_dbm);
        g.snr_db(r.snr_out_db);
        g.range_crlb_m(r.range_crlb_m);
        uint32_t flags = 0;
        if (r.reason == RejectReason::None) flags |= nr5g::msg::MEAS_VALID | nr5g::msg::MEAS_RANGE_VALID;
        if (std::isfinite(r.rssi_dbm)) flags |= nr5g::msg::MEAS_RSSI_VALID;
        if (r.reason == RejectReason::LowSnr) flags |= nr5g::msg::MEAS_LOW_SNR;
        g.flags(flags);
        g.reject_reason(static_cast<uint8_t>(r.reason));
        if (mm.gnbs().size() < nr5g::msg::MAX_GNB) mm.gnbs().push_back(g);
      }
      meas_w->write(mm);
      if (result.reason != RejectReason::None) {
        fix_w->counters().rejected.fetch_add(1, std::memory_order_relaxed);
        std::string ids;
        for (const auto& o : obs) ids += (ids.empty() ? "" : ",") + std::to_string(o.gnb_id);
        log_reject(result.reason, "fix of epoch " + std::to_string(obs.front().epoch_index) + " (heard gNBs " + ids + ")");
        return;
      }
      const auto q = nr5g::ue_receiver::fix_quality(result, cell_list, tdoa);
      nr5g::msg::UeFix f;
      f.robot_id(scenario.robot_id);
      f.header().stamp_ns(epoch_stamp);
      f.epoch(static_cast<uint64_t>(obs.front().epoch_index));
      f.p_AinW(nr5g::dds::to_msg(result.fix.p_UinW));
      for (int i = 0; i < 9; ++i) f.cov()[static_cast<std::size_t>(i)] = result.fix.cov_p_m2(i / 3, i % 3);
      f.clock_bias_m(result.fix.clock_bias_m);
      f.clock_bias_sigma_m(std::sqrt(std::max(0.0, result.fix.clock_bias_var_m2)));
      f.n_gnbs(static_cast<uint32_t>(q.n_used));
      f.residual_rms_m(q.residual_rms_m);
      f.hdop(q.hdop);
      f.heb_m(result.bound.heb_m);
      f.quality(nr5g::msg::FIX_OK);
      fix_w->write(f);
      ++fixes;
    };

    auto cell_r = participant.reader<nr5g::msg::CellInfo>(
        nr5g::dds::topic::kCellInfo, [&](const nr5g::msg::CellInfo& m, const nr5g::dds::ReceiveInfo&) {
          cells[m.gnb_id()] = nr5g::radio_msg::from_msg(m);
          announced = m.n_cells();
          cell_list.clear();
          for (const auto& [id, c] : cells) cell_list.push_back(c);
          receiver.set_cells(cell_list);
          assembler.set_expected(cell_list.size());
          spdlog::info("cell {} learnt ({} known)", m.gnb_id(), cells.size());
        });
    // Subscribe to the PRS only once every announced cell is known, so that
    // no epoch is lost to "unknown gNB" at the start.
    const auto t_cells = nr5g::time::steady_now_ns();
    auto have_cells = [&] {
      std::lock_guard<std::mutex> lock(participant.callback_mutex());
      return announced.load() > 0 && cells.size() >= announced.load();
    };
    while (!have_cells() && !nr5g::shutdown_requested()) {
      if (nr5g::time::to_sec(nr5g::time::steady_now_ns() - t_cells) > service.args().wait_timeout_s) {
        spdlog::warn("{} of {} announced cells known after {:.0f} s: going on with those", cells.size(),
                     announced.load(), service.args().wait_timeout_s);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    auto prs_r = participant.reader<nr5g::msg::PrsObservation>(
        nr5g::dds::topic::kPrs, [&](const nr5g::msg::PrsObservation& m, const nr5g::dds::ReceiveInfo& info) {
          prs_counters = info.counters;
          if (m.robot_id() != scenario.robot_id) return;
          auto out = assembler.add(nr5g::radio_msg::from_msg(m));
          for (const auto& o : out.late) {
            const int64_t now = clock_ns < 0 ? o.stamp_ns : clock_ns + period_ns;
            const auto r = receiver.measure(o, now);
            if (r.reason != RejectReason::None) {
              info.reject();
              log_reject(r.reason, "late PRS of gNB " + std::to_string(o.gnb_id));
            }
          }
          for (const auto& e : out.epochs) process(e);
        });
    // --follow: gnb_emulator reports a stamp once every epoch up to it is written: the
    // epochs it closes are handed out now, complete or not, and the progress
    // goes to the newest of them. Epoch stamps only: a consumer releases IMU
    // between two epochs only once the later one is out, as without this,
    // so the order its inputs meet in does not change. This assumes the
    // progress does not overtake the PRS samples (docs/running.md).
    std::unique_ptr<nr5g::dds::Reader<nr5g::msg::Progress>> gnb_progress_r;
    if (!follow.empty())
      gnb_progress_r = nr5g::dds::progress_reader(participant, follow, [&](nr5g::time::Ns t) {
        if (t < 0) return;
        const int64_t k = t / period_ns;
        for (const auto& e : assembler.close_through(k).epochs) process(e);
        report_progress(k * period_ns);
      });
    status.ready();  // every reader is up: a lockstep robot_sim may start
    while (!nr5g::wait_for_shutdown(std::chrono::milliseconds(500))) {
    }
    {
      std::lock_guard<std::mutex> lock(participant.callback_mutex());
      for (const auto& e : assembler.flush().epochs) process(e);
    }
    gnb_progress_r.reset();
    prs_r.reset();
    cell_r.reset();
    status.set_state("stopping");
    const bool acked = meas_w->flush(5.0) && fix_w->flush(5.0);
    std::string rejects;
    for (std::size_t i = 1; i < receiver.rejects().size(); ++i)
      if (receiver.rejects()[i])
        rejects += fmt::format(" {}={}", nr5g::ue_receiver::to_string(static_cast<RejectReason>(i)),
                               receiver.rejects()[i]);
    spdlog::info("{} epochs, {} fixes; rejects:{}{}", epochs, fixes, rejects.empty() ? " none" : rejects,
                 acked ? "" : " (some readers did not acknowledge everything)");
    return 0;
  });
}
