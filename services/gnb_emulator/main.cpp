// gnb_emulator: the 5G network. Publishes the scenario's cells on
// nr5g/cell_info (transient-local: late receivers learn them) and, per PRS
// epoch and per gNB (the others muted in its slot), the PRS resource received
// at the UE antenna on nr5g/prs, driven by the ground-truth stream. Writes
// the per-epoch ranging and position bounds to <out>/<scenario>/bound.csv
// (the evaluator turns them into the run's radio-inertial PCRB).
#include "nr5g/common/shutdown.hpp"
#include "nr5g/dds/eigen_msg.hpp"
#include "nr5g/dds/input_guard.hpp"
#include "nr5g/dds/service.hpp"
#include "nr5g/dds/status.hpp"
#include "nr5g/gnb_emulator/bound_writer.hpp"
#include "nr5g/gnb_emulator/gnb_node.hpp"
#include "nr5g/pipeline/run_config.hpp"
#include "nr5g/radio_msg/convert.hpp"

int main(int argc, char** argv) {
  nr5g::dds::Service service("gnb_emulator", "nr5g-sam gnb_emulator: 5G NR cells, PRS and CSI-RSSI at the UE");
  std::string out;
  service.cli().add_option("--out,-o", out, "run directory: write <out>/<scenario>/bound.csv (empty: none)");

  return service.run(argc, argv, [&](const nr5g::Scenario& scenario) {
    const auto run = nr5g::pipeline::parse_run_config(scenario);  // every section, checked once
    const auto& radio = run.radio;
    const auto& cells = run.cells;
    std::unique_ptr<nr5g::gnb_emulator::BoundWriter> bound;
    if (!out.empty())
      bound = std::make_unique<nr5g::gnb_emulator::BoundWriter>(out + "/" + scenario.name + "/bound.csv", cells);

    nr5g::dds::Participant participant("gnb_emulator", service.args().dds);
    nr5g::dds::StatusPublisher status(participant);
    auto cell_w = participant.writer<nr5g::msg::CellInfo>(nr5g::dds::topic::kCellInfo);
    auto prs_w = participant.writer<nr5g::msg::PrsObservation>(nr5g::dds::topic::kPrs);
    nr5g::msg::PrsObservation m;
    nr5g::gnb_emulator::GnbNode::Sink sink;
    sink.epoch = [&](const nr5g::gnb_emulator::NetworkEpoch& e) {
      for (const auto& o : e.observations) {
        nr5g::radio_msg::to_msg(o, scenario.robot_id, m);
        prs_w->write(m);
      }
      // The PRU's PRS under its own id (pru.id; every consumer filters robot_id).
      for (const auto& o : e.pru_observations) {
        nr5g::radio_msg::to_msg(o, run.pru.id, m);
        prs_w->write(m);
      }
      if (bound) bound->write(e.bound);
    };
    nr5g::gnb_emulator::GnbNode node(radio, cells, run.channel, scenario.p_AinB, sink, run.pru_site());
    // The surveyed positions (channel.survey_error), not the truth.
    for (const auto& c : node.cells()) {
      // Version 1: the scenario's cells, announced once; a receiver takes a
      // moved gNB only with a higher version (docs/topics.md, "Cell versions").
      auto info = nr5g::radio_msg::to_msg(radio, c, static_cast<uint32_t>(node.cells().size()), 0, 1);
      cell_w->write(info);
    }
    spdlog::info("{} cells on {} ({} at {:.3f} GHz, {} kHz SCS, {} PRBs{}), PRS epochs at {:.1f} Hz", cells.size(),
                 nr5g::dds::topic::kCellInfo.name, radio.band, radio.numerology.carrier_hz * 1e-9,
                 radio.numerology.scs_khz, radio.prs.n_prb,
                 radio.nonstandard_scs ? ", NON-STANDARD PRS numerology (the paper's)" : "", radio.epoch_hz);
    if (!service.wait_for_readers(participant)) return nr5g::shutdown_requested() ? 0 : 4;
    status.set_state("running");

    // Bounded stamps (docs/topics.md, "Stamp rules"): one ground-truth
    // sample 1e6 s ahead would otherwise emit every epoch up to it.
    nr5g::dds::InputGuard guard;
    const auto gt_s = guard.stream(nr5g::dds::topic::kGroundTruth.name);
    auto gt_r = participant.batch_reader<nr5g::msg::GroundTruthBatch>(
        nr5g::dds::topic::kGroundTruth, [&](const nr5g::msg::GroundTruth& g, const nr5g::dds::ReceiveInfo& info) {
          if (g.robot_id() != scenario.robot_id || !guard.admit(gt_s, g.header().stamp_ns(), info.counters)) return;
          node.ground_truth({g.header().stamp_ns(), nr5g::dds::to_eigen(g.p_BinW()), nr5g::dds::to_eigen(g.q_BtoW())});
          // Every epoch up to this stamp is written (ue_receiver closes them on it).
          status.set_scenario_time(g.header().stamp_ns());
        });
    status.ready();  // every reader is up: a lockstep robot_sim may start
    while (!nr5g::wait_for_shutdown(std::chrono::milliseconds(500))) {
    }
    gt_r.reset();
    status.set_state("stopping");
    std::lock_guard<std::mutex> lock(participant.callback_mutex());
    if (bound) bound->close();
    const bool acked = prs_w->flush(5.0);
    spdlog::info("emulated {} PRS epochs; stamps refused: {}{}", node.epochs(), guard.summary(),
                 acked ? "" : " (some readers did not acknowledge everything)");
    return 0;
  });
}
