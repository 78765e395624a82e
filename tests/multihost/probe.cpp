// nr5g_topic_probe (test helper): a Fast DDS subscriber that counts samples
// of the named topics until SIGINT/SIGTERM or --duration, then prints one
// line per topic: "probe TOPIC samples N instances K first_stamp_s F last_stamp_s L".
// Readers use the topic's QoS intent, like the services, so what it counts
// is what a service on this host would get.
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <CLI/CLI.hpp>

#include "nr5g/common/log.hpp"
#include "nr5g/common/shutdown.hpp"
#include "nr5g/dds/participant.hpp"
#include "nr5g/dds/status.hpp"

namespace {

struct Count {
  uint64_t samples = 0;
  std::set<std::tuple<uint32_t, uint32_t, uint32_t>> instances;
  int64_t first_ns = -1, last_ns = -1;
  void add(int64_t stamp_ns, std::tuple<uint32_t, uint32_t, uint32_t> key) {
    ++samples;
    instances.insert(key);
    if (first_ns < 0) first_ns = stamp_ns;
    last_ns = stamp_ns;
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("nr5g_topic_probe: count samples of nr5g topics (test helper)", "nr5g_topic_probe");
  std::vector<std::string> topics;
  double duration_s = 0;
  nr5g::dds::Options dds;
  app.add_option("--topic", topics, "topic to count (repeatable)")->required();
  app.add_option("--duration", duration_s, "stop after this many seconds (0: at SIGINT/SIGTERM)");
  app.add_option("--dds-profiles", dds.profiles_file, "transport profile file");
  app.add_option("--dds-participant", dds.participant_profile, "participant profile");
  app.add_option("--domain", dds.domain, "DDS domain");
  std::string name = "probe";
  app.add_option("--name", name,
                 "process name: with it the probe says ready on nr5g/progress (as a service does), so robot_sim "
                 "--start-with NAME waits for its readers too");
  CLI11_PARSE(app, argc, argv);
  nr5g::log::init("probe", "info");
  nr5g::install_shutdown_handlers();

  std::map<std::string, Count> counts;
  try {
    nr5g::dds::Participant participant(name, dds);
    std::vector<std::shared_ptr<void>> readers;
    using nr5g::dds::ReceiveInfo;
    namespace topic = nr5g::dds::topic;
    for (const auto& topic_name : topics) {
      Count& c = counts[topic_name];
      if (topic_name == topic::kImu.name) {
        readers.push_back(participant.batch_reader<nr5g::msg::ImuBatch>(
            topic::kImu, [&c](const nr5g::msg::Imu& m, const ReceiveInfo&) {
              c.add(m.header().stamp_ns(), {m.robot_id(), 0, 0});
            }));
      } else if (topic_name == topic::kLocalization.name) {
        readers.push_back(participant.batch_reader<nr5g::msg::PoseEstimateBatch>(
            topic::kLocalization, [&c](const nr5g::msg::PoseEstimate& m, const ReceiveInfo&) {
              c.add(m.header().stamp_ns(), {m.robot_id(), 0, 0});
            }));
      } else if (topic_name == topic::kRadioMap.name) {
        readers.push_back(participant.reader<nr5g::msg::RadioMapTile>(
            topic::kRadioMap, [&c](const nr5g::msg::RadioMapTile& m, const ReceiveInfo&) {
              c.add(m.header().stamp_ns(), {m.robot_id(), m.layer(), m.tile_index()});
            }));
      } else if (topic_name == topic::kGroundTruth.name) {
        readers.push_back(participant.batch_reader<nr5g::msg::GroundTruthBatch>(
            topic::kGroundTruth, [&c](const nr5g::msg::GroundTruth& m, const ReceiveInfo&) {
              c.add(m.header().stamp_ns(), {m.robot_id(), 0, 0});
            }));
      } else {
        std::cerr << "nr5g_topic_probe: topic " << topic_name << " not supported\n";
        return 2;
      }
    }
    std::unique_ptr<nr5g::dds::StatusPublisher> status;
    if (name != "probe") {
      status = std::make_unique<nr5g::dds::StatusPublisher>(participant);
      status->ready();
    }
    std::cout << "probe ready" << std::endl;
    if (duration_s > 0)
      nr5g::wait_for_shutdown(std::chrono::milliseconds(static_cast<int64_t>(duration_s * 1000)));
    else
      while (!nr5g::wait_for_shutdown(std::chrono::milliseconds(1000))) {
      }
    std::lock_guard<std::mutex> lock(participant.callback_mutex());
    for (const auto& [topic_name, c] : counts)
      std::cout << "probe " << topic_name << " samples " << c.samples << " instances " << c.instances.size()
                << " first_stamp_s " << static_cast<double>(c.first_ns) * 1e-9 << " last_stamp_s "
                << static_cast<double>(c.last_ns) * 1e-9 << std::endl;
  } catch (const nr5g::dds::DdsError& e) {
    std::cerr << "nr5g_topic_probe: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
