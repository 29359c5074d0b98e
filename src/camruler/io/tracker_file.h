// The --tracker argument: a built-in tracker name (bytetrack, botsort) or an Ultralytics tracker
// YAML file, read here and parsed by track/tracker_config.h.
//
//   TrackerFileLoad load = load_tracker_file("my_tracker.yaml");
//   for (const auto& w : load.warnings) warn(w);
//   if (!load.config) fail(load.error, load.not_a_file ? usage : input);
#pragma once

#include "camruler/track/tracker_config.h"

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace camruler::io {

// A tracker file is a few hundred bytes; anything far larger is not one.
inline constexpr std::size_t kMaxTrackerFileBytes = 1u << 20;

struct TrackerFileLoad {
  std::optional<track::TrackerConfig> config;  // nullopt: error says why
  std::string error;                           // one sentence, naming the file
  std::vector<std::string> warnings;           // "FILE: unknown key 'x', ignored"
  bool not_a_file = false;  // neither a built-in name nor an existing path: a usage error
};

TrackerFileLoad load_tracker_file(const std::string& spec);

}  // namespace camruler::io
