// Harness pru: the pru shell's handlers (services/pru/main.cpp) on hostile
// nr5g/cell_info, nr5g/prs and progress (control: close the epochs up to a
// stamp), world rma_fr1_pru. Invariant: every published correction set holds
// finite corrections with a finite, positive sigma.
#include "fuzz_run.hpp"
#include "nr5g/pru/pru_node.hpp"
#include "nr5g/radio_msg/convert.hpp"

NR5G_FUZZ_TARGET(pru) {
  using namespace nr5g;
  const auto& run = fuzz::run_config("rma_fr1_pru", "default");
  pru::PruNode::Sink sink;
  sink.reject = [](pru::PruReject, const std::string&) {};
  sink.epoch = [&](const pru::PruEpochResult& r) {
    for (const auto& g : r.corrections.gnbs)
      NR5G_FUZZ_REQUIRE(std::isfinite(g.correction_m) && std::isfinite(g.sigma_m) && g.sigma_m > 0);
  };
  pru::PruNode node(run.radio, run.rx, run.pru, run.epoch_ns(), sink);
  fuzz::Bus bus;
  bus.cell_info = [&](const msg::CellInfo& c) { (void)node.cell(radio_msg::from_msg(c), c.n_cells()); };
  bus.prs = [&](const msg::PrsObservation& p) {
    // The seeds carry the robot's PRS: any robot id is taken as the PRU's
    // here (the shell filters on run.pru.id; the handler is the same).
    node.prs(radio_msg::from_msg(p));
  };
  bus.control = [&](const uint8_t* b, std::size_t n) {
    const int64_t t = fuzz::int64_of(b, n);
    if (t >= 0) node.close_through(t / run.epoch_ns());
  };
  fuzz::play(data, size, bus);
  node.flush();
  return 0;
}
