// The radio chain over DDS: gnb_emulator -> ue_receiver, through the launcher
// and against bad input.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>

#include "nr5g/common/scenario.hpp"
#include "nr5g/dds/participant.hpp"
#include "nr5g/evaluator/metrics.hpp"
#include "nr5g/gnb_emulator/gnb_emulator.hpp"
#include "nr5g/radio_msg/convert.hpp"
#include "process.hpp"

// The chain through the launcher (every fix, every bound row) is checked by
// tests/e2e with all seven processes.

// Bad PRS never crashes the receiver: each is rejected, counted in
// nr5g/status, and good epochs still give fixes.
TEST(UeReceiverDds, BadPrsIsRejectedCountedAndSurvived) {
  const int domain = 132;
  const auto scenario = nr5g::load_scenario("smoke", "default");
  const auto radio = nr5g::radio::parse_radio(scenario.root);
  const auto cells = nr5g::radio::parse_cells(scenario.root, radio);
  nr5g::gnb_emulator::GnbEmulator emulator(radio, cells, nr5g::gnb_emulator::parse_channel(scenario.root));

  nr5g::dds::Options opts;
  opts.domain = domain;
  nr5g::dds::Participant p("bad_input_test", opts);
  auto cell_w = p.writer<nr5g::msg::CellInfo>(nr5g::dds::topic::kCellInfo);
  auto prs_w = p.writer<nr5g::msg::PrsObservation>(nr5g::dds::topic::kPrs);
  std::atomic<int> fixes{0};
  std::atomic<uint64_t> prs_rejected{0};
  auto fix_r = p.reader<nr5g::msg::UeFix>(nr5g::dds::topic::kUeFix,
                                          [&](const nr5g::msg::UeFix&, const nr5g::dds::ReceiveInfo&) { ++fixes; });
  auto status_r = p.reader<nr5g::msg::ProcessStatus>(
      nr5g::dds::topic::kStatus, [&](const nr5g::msg::ProcessStatus& s, const nr5g::dds::ReceiveInfo&) {
        if (s.process() != "ue_receiver") return;
        for (const auto& t : s.topics())
          if (t.topic() == "nr5g/prs" && !t.is_writer()) prs_rejected = t.rejected();
      });
  for (const auto& c : cells) {
    auto m = nr5g::radio_msg::to_msg(radio, c, static_cast<uint32_t>(cells.size()), 0);
    cell_w->write(m);
  }
  nr5g::test::Process rx({nr5g::test::bin("ue_receiver"), "--scenario", "smoke", "--domain", std::to_string(domain),
                          "--wait", "nr5g/ue_fix:1"});
  ASSERT_TRUE(nr5g::test::eventually([&] { return prs_w->matched() >= 1; }, std::chrono::seconds(20))) << rx.output();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the latched cells arrive

  const int64_t period = emulator.epoch_period_ns();
  nr5g::msg::PrsObservation m;
  auto send_epoch = [&](int64_t k, const std::function<void(nr5g::radio::PrsObservation&)>& corrupt) {
    for (auto o : emulator.epoch(k, k * period, Eigen::Vector3d(0, 0, 1))) {
      corrupt(o);
      nr5g::radio_msg::to_msg(o, scenario.robot_id, m);
      prs_w->write(m);
    }
  };
  send_epoch(0, [](nr5g::radio::PrsObservation&) {});
  send_epoch(1, [](nr5g::radio::PrsObservation& o) { o.res[3] = {std::nanf(""), 0.0f}; });  // NaN RE
  send_epoch(2, [](nr5g::radio::PrsObservation& o) { o.gnb_id += 100; });                   // unknown gNBs
  send_epoch(3, [](nr5g::radio::PrsObservation& o) { o.res.resize(o.res.size() / 2); });    // wrong layout
  send_epoch(4, [](nr5g::radio::PrsObservation& o) { o.rssi_dbm = INFINITY; });             // inf RSSI
  send_epoch(5, [](nr5g::radio::PrsObservation&) {});
  send_epoch(6, [](nr5g::radio::PrsObservation&) {});  // closes epoch 5 (and is itself flushed at the end)

  EXPECT_TRUE(nr5g::test::eventually([&] { return fixes.load() >= 2; }, std::chrono::seconds(10))) << rx.output();
  // 4 corrupted epochs of 5 observations each
  EXPECT_TRUE(nr5g::test::eventually([&] { return prs_rejected.load() >= 20; }, std::chrono::seconds(10)))
      << "rejected " << prs_rejected.load() << "\n"
      << rx.output();
  EXPECT_TRUE(rx.running()) << rx.output();
  rx.signal(SIGINT);
  EXPECT_EQ(rx.wait(std::chrono::seconds(20)), 0) << rx.output();
  EXPECT_EQ(fixes.load(), 3) << "epochs 0, 5 and 6 only\n" << rx.output();
  EXPECT_NE(rx.output().find("non_finite"), std::string::npos) << rx.output();
  EXPECT_NE(rx.output().find("unknown_gnb"), std::string::npos) << rx.output();
}

// An outage of every gNB: factor_graph keeps localising on IMU and odometry,
// says so in nr5g/status ("degraded"), and is "running" again once the
// ranges are back.
TEST(FactorGraphDds, FlagsCoastingInStatusDuringAnOutageAndRecovers) {
  const std::string dir = testing::TempDir() + "/outage";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string scenario = dir + "/outage.yaml";
  {
    std::ifstream in(std::string(NR5G_SOURCE_DIR) + "/config/scenarios/smoke.yaml");
    std::ofstream out(scenario);
    std::string l;
    while (std::getline(in, l)) {
      if (l.rfind("name:", 0) == 0) l = "name: outage";
      if (l.rfind("duration_s:", 0) == 0) l = "duration_s: 40";
      out << l << "\n";
      if (l == "channel:") out << "  outages: [{start_s: 20, duration_s: 8}]\n";
    }
  }
  const int domain = 133;
  nr5g::dds::Options opts;
  opts.domain = domain;
  nr5g::dds::Participant p("outage_probe", opts);
  std::mutex m;
  std::vector<std::pair<int64_t, std::string>> states;  // (scenario ns, state) of factor_graph
  auto status_r = p.reader<nr5g::msg::ProcessStatus>(
      nr5g::dds::topic::kStatus, [&](const nr5g::msg::ProcessStatus& s, const nr5g::dds::ReceiveInfo&) {
        if (s.process() != "factor_graph") return;
        std::lock_guard<std::mutex> lock(m);
        const std::string state = s.state().to_string();
        if (states.empty() || states.back().second != state) states.emplace_back(s.header().stamp_ns(), state);
      });
  const auto [code, log] = nr5g::test::run(
      {nr5g::test::bin("nr5g_launch"), std::string(NR5G_SOURCE_DIR) + "/deploy/stacks/experiment.yaml", "--set",
       "scenario=" + scenario, "--set", "rate=2", "--set", "out=" + dir, "--set", "domain=" + std::to_string(domain)},
      {}, std::chrono::seconds(120));
  ASSERT_EQ(code, 0) << log;
  EXPECT_NE(log.find("coasting on IMU and wheel odometry"), std::string::npos) << log;
  EXPECT_NE(log.find("radio back"), std::string::npos) << log;
  {
    std::lock_guard<std::mutex> lock(m);
    std::string seq;
    for (const auto& [t, s] : states) seq += s + " ";
    EXPECT_NE(seq.find("running degraded running"), std::string::npos) << seq;
  }
  // Localization never stops: no gap in the 200 Hz output through the outage.
  const auto loc = nr5g::eval::read_tum(dir + "/outage/default/localization.tum");
  ASSERT_GT(loc.size(), 1000u);
  int64_t max_gap = 0;
  for (std::size_t i = 1; i < loc.size(); ++i) max_gap = std::max(max_gap, loc[i].stamp_ns - loc[i - 1].stamp_ns);
  EXPECT_LE(max_gap, 5'000'000) << "a gap of " << max_gap << " ns in the 200 Hz output";
  const auto gt = nr5g::eval::read_tum(dir + "/outage/ground_truth.tum");
  const auto during = nr5g::eval::error_2d(gt, loc, 20'000'000'000, 28'000'000'000);
  const auto after = nr5g::eval::error_2d(gt, loc, 31'000'000'000, 40'000'000'000);
  std::printf("outage: localization 2D RMSE %.4f m during the 8 s outage, %.4f m from 3 s after it\n", during.rmse_m,
              after.rmse_m);
  EXPECT_LT(during.rmse_m, 1.0) << "bounded on IMU and odometry";
  EXPECT_LT(after.rmse_m, 0.05) << "recovered after the ranges return";
}
