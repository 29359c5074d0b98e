#include "camruler/eval/method_tables.h"

#include "camruler/eval/text_format.h"

#include <algorithm>
#include <cmath>

namespace camruler::eval {
namespace {

const char* kMethodNames[2] = {"plane", "bbox"};

}  // namespace

void ErrorStat::add(double measured, double truth) {
  abs_sum += std::abs(measured - truth);
  pct_sum += 100.0 * std::abs(measured - truth) / truth;
  ++n;
}

double ErrorStat::mae() const {
  return n ? abs_sum / n : NAN;
}

double ErrorStat::mape() const {
  return n ? pct_sum / n : NAN;
}

std::string MethodTables::add(const measure::MeasureReport& plane,
                              const measure::MeasureReport& bbox, const synth::SceneTruth& truth) {
  std::string lines;
  const measure::MeasureReport* reports[2] = {&plane, &bbox};
  for (int m = 0; m < 2; ++m) {
    const measure::MeasureReport& report = *reports[m];
    if (m == 0) {
      auto& f = sheet_found_[truth.lighting];
      f.second++;
      f.first += report.ok();
    }
    if (!report.ok()) continue;
    for (const auto& t : truth.objects) {
      if (t.height_mm > 0 || t.overhangs_sheet || !t.fully_visible) continue;  // flat, on the sheet
      if (m == 0) ++objects_;
      // Match by image position: the nearest measured centre within a third of the object's size.
      const measure::ObjectMeasurement* best = nullptr;
      double best_d = 1e18;
      for (const auto& o : report.objects) {
        const double d = cv::norm(o.center_in_image - t.center_in_image);
        if (d < best_d) best_d = d, best = &o;
      }
      const double px_per_mm = 1.0 / std::max(report.mm_per_px_at_center, 1e-9);
      if (!best || best_d > 0.33 * t.metrics.width_mm * px_per_mm + 3) continue;
      if (m == 0) ++objects_found_;
      lines += formatted(
          "%s tilt %5.1f %-10s %-9s length %8.3f (true %8.3f)  width %8.3f (true %8.3f)\n",
          kMethodNames[m], truth.tilt_deg, truth.lighting.c_str(), t.kind.c_str(),
          best->metrics.length_mm, t.metrics.length_mm, best->metrics.width_mm, t.metrics.width_mm);
      for (auto [measured, true_v] : {std::pair{best->metrics.length_mm, t.metrics.length_mm},
                                      std::pair{best->metrics.width_mm, t.metrics.width_mm}}) {
        by_kind_[m][t.kind].add(measured, true_v);
        by_lighting_[m][truth.lighting].add(measured, true_v);
        (truth.tilt_deg <= 10 ? tilt_low_[m] : tilt_high_[m]).add(measured, true_v);
      }
    }
  }
  return lines;
}

std::string MethodTables::text(int scenes) const {
  std::string out = formatted(
      "\ncamruler eval measure: %d scenes, %d flat objects on the sheet, %d matched (plane)\n",
      scenes, objects_, objects_found_);
  out += "\nLength and width error per object type (flat objects)\n";
  out += formatted("  %-12s %6s | %10s %8s | %10s %8s\n", "type", "n", "plane MAE", "plane %",
                   "bbox MAE", "bbox %");
  for (const auto& [kind, s] : by_kind_[0]) {
    const ErrorStat& b = by_kind_[1].count(kind) ? by_kind_[1].at(kind) : ErrorStat{};
    out += formatted("  %-12s %6d | %7.3f mm %7.2f%% | %7.3f mm %7.2f%%\n", kind.c_str(), s.n,
                     s.mae(), s.mape(), b.mae(), b.mape());
  }
  out += "\nPer lighting condition\n";
  out +=
      formatted("  %-12s %14s | %10s | %10s\n", "lighting", "sheet found", "plane MAE", "bbox MAE");
  int found = 0, total = 0;
  for (const auto& [light, f] : sheet_found_) {
    found += f.first;
    total += f.second;
    const ErrorStat p = by_lighting_[0].count(light) ? by_lighting_[0].at(light) : ErrorStat{};
    const ErrorStat b = by_lighting_[1].count(light) ? by_lighting_[1].at(light) : ErrorStat{};
    out += formatted("  %-12s %4d/%-4d %5.1f%% | %7.3f mm | %7.3f mm\n", light.c_str(), f.first,
                     f.second, 100.0 * f.first / std::max(1, f.second), p.mae(), b.mae());
  }
  out += formatted("  %-12s %4d/%-4d %5.1f%%\n", "all", found, total,
                   100.0 * found / std::max(1, total));
  out += "\nFlat objects by camera tilt (MAE of length and width)\n";
  out += formatted("  %-14s | %10s (n) | %10s (n)\n", "tilt", "plane", "bbox");
  out += formatted("  %-14s | %7.3f mm (%d) | %7.3f mm (%d)\n", "0-10 deg", tilt_low_[0].mae(),
                   tilt_low_[0].n, tilt_low_[1].mae(), tilt_low_[1].n);
  out += formatted("  %-14s | %7.3f mm (%d) | %7.3f mm (%d)\n", "10-50 deg", tilt_high_[0].mae(),
                   tilt_high_[0].n, tilt_high_[1].mae(), tilt_high_[1].n);
  return out;
}

}  // namespace camruler::eval
