// Harness ue_receiver: the shell's per-sample handlers (services/ue_receiver/
// main.cpp) on hostile nr5g/cell_info, nr5g/prs, nr5g/pru_corrections and
// progress (control records: a stamp that closes the epochs up to it, the
// --follow path): CellGuard + admit_cell, the per-gNB InputGuard streams,
// ReceiverNode. The input's length (odd/even) picks the world: smoke (waveform PRS) or rma_fr1_pru
// (TDoA, PRU corrections on). Invariants: every published epoch newer than
// the last, every fix and every valid range finite with a finite covariance
// and positive sigma.
#include "fuzz_run.hpp"
#include "nr5g/dds/input_guard.hpp"
#include "nr5g/radio/cell_guard.hpp"
#include "nr5g/radio_msg/convert.hpp"
#include "nr5g/ue_receiver/receiver_node.hpp"

NR5G_FUZZ_TARGET(ue_receiver) {
  using namespace nr5g;
  const auto& run = fuzz::run_config((size & 1) ? "rma_fr1_pru" : "smoke", "default");
  const uint32_t robot = run.scenario.robot_id;
  int64_t last_epoch_ns = INT64_MIN;
  int64_t newest_admitted_ns = INT64_MIN;  // the newest PRS stamp the shell's guard let through
  ue_receiver::ReceiverNode::Sink sink;
  sink.reject = [](ue_receiver::RejectKind, ue_receiver::RejectReason, const std::string&) {};
  sink.pru_refused = [](ue_receiver::PruRefusal, const std::string&) {};
  sink.epoch = [&](const ue_receiver::ReceiverEpoch& e) {
    NR5G_FUZZ_REQUIRE(e.stamp_ns > last_epoch_ns);
    // An epoch is never stamped beyond the checked stamps (by more than an epoch).
    NR5G_FUZZ_REQUIRE(e.stamp_ns >= 0 && e.stamp_ns - 2 * run.epoch_ns() <= newest_admitted_ns);
    last_epoch_ns = e.stamp_ns;
    for (const auto& g : e.measurements.gnbs)
      if (g.flags & radio::kMeasRangeValid)
        NR5G_FUZZ_REQUIRE(std::isfinite(g.range_m) && std::isfinite(g.range_sigma_m) && g.range_sigma_m > 0);
    if (!e.has_fix()) return;
    const auto& fix = e.result.fix;
    NR5G_FUZZ_REQUIRE(fuzz::finite(fix.p_UinW) && fuzz::finite(fix.cov_p_m2));
    NR5G_FUZZ_REQUIRE(fix.cov_p_m2(0, 0) >= 0 && fix.cov_p_m2(1, 1) >= 0 && fix.cov_p_m2(2, 2) >= 0);
  };
  ue_receiver::ReceiverNode node(run.radio, run.rx, run.epoch_ns(), run.tdoa(), sink);
  dds::InputGuard guard;
  std::map<uint32_t, time::StampGuard::StreamId> prs_streams;
  radio::CellGuard cell_guard;
  fuzz::Bus bus;
  bus.cell_info = [&](const msg::CellInfo& m) {
    const auto c = radio_msg::from_msg(m);
    if (!dds::admit_cell(cell_guard, c.gnb_id, c.p_GinW, m.version(), nullptr)) return;
    if (!node.cell(c, m.n_cells())) return;
    if (prs_streams.count(c.gnb_id) == 0)
      prs_streams[c.gnb_id] = guard.stream("nr5g/prs gNB " + std::to_string(c.gnb_id));
  };
  if (run.rx.pru.enabled) bus.pru = [&](const msg::PruCorrections& m) { node.pru_corrections(radio_msg::from_msg(m)); };
  bus.prs = [&](const msg::PrsObservation& m) {
    if (m.robot_id() != robot) return;
    if (const auto it = prs_streams.find(m.gnb_id());
        it != prs_streams.end() && !guard.admit(it->second, m.header().stamp_ns(), nullptr))
      return;
    else if (it != prs_streams.end())
      newest_admitted_ns = std::max(newest_admitted_ns, m.header().stamp_ns());
    node.prs(radio_msg::from_msg(m));
  };
  bus.control = [&](const uint8_t* b, std::size_t n) {
    const int64_t t = fuzz::int64_of(b, n);
    if (t < 0) return;
    node.close_through(t / node.epoch_period_ns());
  };
  fuzz::play(data, size, bus);
  node.flush();
  return 0;
}
