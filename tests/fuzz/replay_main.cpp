// nr5g_fuzz_replay HARNESS PATH...: replays inputs (files, or directories of
// them) through a harness without libFuzzer: the committed seed corpora and
// every crash input found so far, as a unit test (tests/fuzz/CMakeLists.txt).
// A broken invariant aborts; ASan/UBSan (./nr5g sanitize) report the rest.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "fuzz_util.hpp"

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  auto& all = nr5g::fuzz::targets();
  if (argc < 3 || all.count(argv[1]) == 0) {
    std::fprintf(stderr, "usage: nr5g_fuzz_replay HARNESS PATH...\nharnesses:");
    for (const auto& [name, t] : all) std::fprintf(stderr, " %s", name.c_str());
    std::fprintf(stderr, "\n");
    return 2;
  }
  const auto& target = all.at(argv[1]);
  std::vector<fs::path> files;
  for (int i = 2; i < argc; ++i) {
    const fs::path p(argv[i]);
    if (fs::is_directory(p)) {
      for (const auto& e : fs::recursive_directory_iterator(p))
        if (e.is_regular_file() && e.path().filename().string()[0] != '.') files.push_back(e.path());
    } else if (fs::exists(p)) {
      files.push_back(p);
    } else {
      std::printf("%s: none (no such file or directory)\n", argv[i]);
    }
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    std::fprintf(stderr, "no inputs under the given paths\n");
    return 2;
  }
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::printf("%s: %s (%zu bytes)\n", argv[1], f.string().c_str(), bytes.size());
    std::fflush(stdout);
    target(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  }
  std::printf("%s: %zu inputs replayed, every invariant held\n", argv[1], files.size());
  return 0;
}
