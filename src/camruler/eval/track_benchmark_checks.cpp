#include "camruler/eval/track_benchmark_checks.h"

#include <cstdio>

namespace camruler::eval {

std::vector<BenchmarkCheck> track_benchmark_checks(const TrackBenchmarkReports& reports) {
  const char* noise_names[2] = {"exact", "noisy"};
  const char* tracker_names[2] = {"bytetrack", "botsort"};
  std::vector<BenchmarkCheck> checks;
  char line[200];
  for (int n = 0; n < 2; ++n) {
    const int byte_sw = reports[n][0].id_switches, bot_sw = reports[n][1].id_switches;
    std::snprintf(line, sizeof line, "%s: botsort ID switches %d <= half of bytetrack's %d",
                  noise_names[n], bot_sw, byte_sw);
    checks.push_back({line, 2 * bot_sw <= byte_sw});
    for (int t = 0; t < 2; ++t) {
      const double need = n == 0 ? 0.9 : 0.75;
      std::snprintf(line, sizeof line, "%s: %s MOTA %.3f >= %.2f", noise_names[n], tracker_names[t],
                    reports[n][t].mota, need);
      checks.push_back({line, reports[n][t].mota >= need});
    }
  }
  return checks;
}

}  // namespace camruler::eval
