// nr5g_config_keys: prints the reference of every scenario key, generated
// from the parsers (docs/configuration-keys.md; tests/pipeline checks that
// the file is current).
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "nr5g/common/config.hpp"
#include "nr5g/pipeline/key_reference.hpp"

int main(int argc, char** argv) {
  CLI::App app("nr5g-sam: the scenario key reference, from the parsers (docs/configuration-keys.md)",
               "nr5g_config_keys");
  std::string dir = std::string(NR5G_SOURCE_DIR) + "/config/scenarios";
  app.add_option("--scenarios", dir, "folder of scenario files to parse")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    std::cout << nr5g::pipeline::key_reference(dir);
  } catch (const nr5g::config::ConfigError& e) {
    std::cerr << "configuration error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
