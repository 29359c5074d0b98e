// The "done when" lines of the tracking benchmark (docs/TRACKING.md, `camruler eval track
// --synthetic`): under camera motion BoT-SORT has at most half of ByteTrack's ID switches, and both
// reach a MOTA of 0.9 on exact detections and 0.75 on noisy ones.
#pragma once

#include "camruler/track/mot_metrics.h"

#include <array>
#include <string>
#include <vector>

namespace camruler::eval {

struct BenchmarkCheck {
  std::string what;  // "exact: botsort MOTA 0.953 >= 0.90"
  bool pass = false;
};

// The whole benchmark's figures by detection noise (exact, noisy) and tracker (bytetrack, botsort).
using TrackBenchmarkReports = std::array<std::array<track::MotReport, 2>, 2>;

std::vector<BenchmarkCheck> track_benchmark_checks(const TrackBenchmarkReports& reports);

}  // namespace camruler::eval
