#include "camruler/io/tracker_file.h"

#include <filesystem>
#include <fstream>
#include <iterator>

namespace camruler::io {

TrackerFileLoad load_tracker_file(const std::string& spec) {
  TrackerFileLoad load;
  if (auto builtin = track::builtin_tracker_config(spec)) {
    load.config = builtin;
    return load;
  }
  std::error_code ec;
  const bool exists = std::filesystem::exists(spec, ec);
  std::ifstream file(spec, std::ios::binary);
  if (!file || (exists && !std::filesystem::is_regular_file(spec, ec))) {
    load.error =
        "--tracker must be bytetrack, botsort or a tracker YAML file; '" + spec + "' is neither.";
    load.not_a_file = !exists;
    return load;
  }
  std::string text;
  text.resize(kMaxTrackerFileBytes + 1);
  file.read(text.data(), std::streamsize(text.size()));
  text.resize(std::size_t(file.gcount()));
  if (text.size() > kMaxTrackerFileBytes) {
    load.error = spec + ": over 1 MB, not a tracker file.";
    return load;
  }
  track::TrackerConfigParse parse = track::parse_tracker_config(text);
  for (const std::string& w : parse.warnings) load.warnings.push_back(spec + ": " + w);
  if (!parse.config) load.error = spec + ": " + parse.error;
  load.config = parse.config;
  return load;
}

}  // namespace camruler::io
