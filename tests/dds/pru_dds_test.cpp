// The PRU over DDS: the pru process measures the PRS published under its id,
// publishes nr5g/pru_corrections, and ue_receiver applies them to the
// robot's ranges (MEAS_PRU_CORRECTED in nr5g/ue_measurements).
#include <atomic>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include <gtest/gtest.h>

#include "nr5g/dds/participant.hpp"
#include "nr5g/gnb_emulator/gnb_emulator.hpp"
#include "nr5g/pipeline/run_config.hpp"
#include "nr5g/radio_msg/convert.hpp"
#include "process.hpp"

TEST(PruDds, CorrectionsReachUeReceiverAndMarkItsRanges) {
  // rma_fr1_pru in measurement mode, every link LoS: quick, and every gNB corrected.
  const std::string dir = testing::TempDir() + "/pru_dds";
  std::filesystem::create_directories(dir);
  const std::string scenario = dir + "/pru_dds.yaml";
  {
    std::ofstream out(scenario);
    out << "base: " << NR5G_SOURCE_DIR << "/config/scenarios/rma_fr1_pru.yaml\nname: pru_dds\n"
        << "channel: {mode: measurement, los_state: {stochastic: false}}\n";
  }
  const auto run = nr5g::pipeline::load_run_config(scenario, "default");
  nr5g::gnb_emulator::GnbEmulator emu(run.radio, run.cells, run.channel);
  emu.add_pru(run.pru.id, run.pru.surveyed_position_m);
  const int domain = 141;
  nr5g::dds::Options opts;
  opts.domain = domain;
  nr5g::dds::Participant p("pru_dds_test", opts);
  auto cell_w = p.writer<nr5g::msg::CellInfo>(nr5g::dds::topic::kCellInfo);
  auto prs_w = p.writer<nr5g::msg::PrsObservation>(nr5g::dds::topic::kPrs);
  std::mutex mu;
  std::vector<nr5g::radio::PruCorrections> sets;
  std::atomic<int> corrected{0}, epochs{0};
  auto corr_r = p.reader<nr5g::msg::PruCorrections>(
      nr5g::dds::topic::kPruCorrections, [&](const nr5g::msg::PruCorrections& m, const nr5g::dds::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(mu);
        sets.push_back(nr5g::radio_msg::from_msg(m));
      });
  auto meas_r = p.reader<nr5g::msg::UeMeasurements>(
      nr5g::dds::topic::kUeMeasurements, [&](const nr5g::msg::UeMeasurements& m, const nr5g::dds::ReceiveInfo&) {
        ++epochs;
        for (const auto& g : m.gnbs())
          if (g.flags() & nr5g::msg::MEAS_PRU_CORRECTED) ++corrected;
      });
  for (const auto& c : run.cells) {
    auto m = nr5g::radio_msg::to_msg(run.radio, c, static_cast<uint32_t>(run.cells.size()), 0);
    cell_w->write(m);
  }
  const std::string d = std::to_string(domain);
  nr5g::test::Process pru(
      {nr5g::test::bin("pru"), "--scenario", scenario, "--domain", d, "--wait", "nr5g/pru_corrections:1"});
  nr5g::test::Process rx(
      {nr5g::test::bin("ue_receiver"), "--scenario", scenario, "--domain", d, "--wait", "nr5g/ue_measurements:1"});
  ASSERT_TRUE(nr5g::test::eventually([&] { return prs_w->matched() >= 2; }, std::chrono::seconds(30)))
      << pru.output() << rx.output();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the latched cells arrive

  const int64_t period = emu.epoch_period_ns();
  nr5g::msg::PrsObservation m;
  int64_t k = 0;
  auto ue_epoch = [&] {
    for (const auto& o : emu.epoch(k, k * period, Eigen::Vector3d(10, 5, 1))) {
      nr5g::radio_msg::to_msg(o, run.scenario.robot_id, m);
      prs_w->write(m);
    }
  };
  // Three PRU epochs (each after the UE's epoch of the same index).
  for (int j = 0; j < 3; ++j, k += run.pru.every_n_epochs) {
    ue_epoch();
    for (const auto& o : emu.pru_epoch(k, k * period)) {
      nr5g::radio_msg::to_msg(o, run.pru.id, m);
      prs_w->write(m);
    }
  }
  ASSERT_TRUE(nr5g::test::eventually(
      [&] {
        std::lock_guard<std::mutex> lock(mu);
        return !sets.empty() && sets.back().gnbs.size() == run.cells.size() && sets.back().gnbs[0].epochs_used >= 2;
      },
      std::chrono::seconds(15)))
      << pru.output();
  // The robot's epochs after them: corrected ranges (the latched set may
  // reach ue_receiver a little after ours; keep sending until it has).
  EXPECT_TRUE(nr5g::test::eventually(
      [&] {
        ue_epoch();
        ++k;
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        return corrected.load() >= 5;
      },
      std::chrono::seconds(15)))
      << rx.output();
  {
    std::lock_guard<std::mutex> lock(mu);
    ASSERT_FALSE(sets.empty());
    EXPECT_EQ(sets.back().pru_id, run.pru.id);
    EXPECT_EQ(sets.back().p_surveyed, run.pru.surveyed_position_m);
    for (const auto& g : sets.back().gnbs) {
      EXPECT_TRUE(std::isfinite(g.correction_m));
      EXPECT_GT(g.sigma_m, 0.0);
    }
  }
  EXPECT_GT(epochs.load(), 0);
  pru.signal(SIGINT);
  rx.signal(SIGINT);
  EXPECT_EQ(pru.wait(std::chrono::seconds(20)), 0) << pru.output();
  EXPECT_EQ(rx.wait(std::chrono::seconds(20)), 0) << rx.output();
  EXPECT_NE(pru.output().find("PRU epochs"), std::string::npos) << pru.output();
  EXPECT_NE(rx.output().find("ranges PRU-corrected"), std::string::npos) << rx.output();
}
