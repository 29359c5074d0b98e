// The inputs a fuzz harness kept (tests/fuzz/<harness>/) and those that crashed before a fix
// (tests/fuzz/regressions/<harness>/), for the tests that replay them.
#pragma once

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace camruler::fuzz_replay {

inline std::vector<std::filesystem::path> fuzz_inputs(const std::string& harness) {
  std::vector<std::filesystem::path> files;
  for (const std::string& dir : {"tests/fuzz/" + harness, "tests/fuzz/regressions/" + harness}) {
    const std::filesystem::path path = std::filesystem::path(CAMRULER_SOURCE_DIR) / dir;
    if (!std::filesystem::is_directory(path)) continue;
    for (const auto& entry : std::filesystem::directory_iterator(path)) files.push_back(entry);
  }
  return files;
}

inline std::string file_contents(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

}  // namespace camruler::fuzz_replay
