#include "nr5g/dds/service.hpp"

#include "nr5g/common/log.hpp"
#include "nr5g/common/shutdown.hpp"

namespace nr5g::dds {

Service::Service(std::string name, std::string description)
    : name_(std::move(name)), app_(std::move(description), name_) {
  app_.add_option("--scenario,-s", args_.scenario,
                  "scenario name (config/scenarios/NAME.yaml) or path to a scenario file")
      ->capture_default_str();
  app_.add_option("--profile,-p", args_.profile, "processing profile: default | paper")
      ->check(CLI::IsMember({"default", "paper"}))
      ->capture_default_str();
  app_.add_option("--log-level", args_.log_level, "trace|debug|info|warn|error|critical|off")
      ->capture_default_str();
  app_.add_option("--dds-profiles", args_.dds.profiles_file,
                  "Fast DDS transport profile file (default $NR5G_DDS_PROFILES or config/dds/local.xml)");
  app_.add_option("--dds-participant", args_.dds.participant_profile,
                  "participant profile name in that file (default $NR5G_DDS_PARTICIPANT or nr5g_local)");
  app_.add_option("--domain", args_.dds.domain, "DDS domain id (default $NR5G_DOMAIN or 0)")
      ->check(CLI::Range(0, 232));
}

int Service::run(int argc, char** argv, const std::function<int(const Scenario&)>& body) {
  try {
    app_.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app_.exit(e);
  }
  try {
    log::init(name_, args_.log_level);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", name_.c_str(), e.what());
    return 2;
  }
  install_shutdown_handlers();
  try {
    const Scenario scenario = load_scenario(args_.scenario, args_.profile);
    return body(scenario);
  } catch (const config::ConfigError& e) {
    spdlog::critical("configuration error: {}", e.what());
    return 2;
  } catch (const DdsError& e) {
    spdlog::critical("DDS error: {}", e.what());
    return 3;
  } catch (const std::exception& e) {
    spdlog::critical("fatal: {}", e.what());
    return 1;
  }
}

}  // namespace nr5g::dds
