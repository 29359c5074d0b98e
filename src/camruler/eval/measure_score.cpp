#include "camruler/eval/measure_score.h"

#include "camruler/eval/silhouette_match.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace camruler::eval {
namespace {

std::pair<double, double> long_short(double a, double b) {
  return {std::max(a, b), std::min(a, b)};
}

}  // namespace

double sheet_corner_error(const std::array<cv::Point2d, 4>& reported,
                          const std::array<cv::Point2d, 4>& truth) {
  double best = std::numeric_limits<double>::infinity();
  for (int start = 0; start < 4; ++start) {
    for (int direction : {1, -1}) {
      double worst = 0;
      for (int i = 0; i < 4; ++i)
        worst = std::max(worst, cv::norm(reported[i] - truth[(start + direction * i + 4) % 4]));
      best = std::min(best, worst);
    }
  }
  return best / std::max(cv::norm(truth[0] - truth[2]), 1e-12);
}

double footprint_error_mm(double length_mm, double width_mm, double true_length_mm,
                          double true_width_mm) {
  const auto [l, w] = long_short(length_mm, width_mm);
  const auto [tl, tw] = long_short(true_length_mm, true_width_mm);
  return (std::abs(l - tl) + std::abs(w - tw)) / 2;
}

SceneScore score_scene(const TrueScene& truth, const ReportedScene& reported) {
  SceneScore score;
  score.sheet_found = reported.sheet_found;
  if (reported.sheet_found && reported.sheet_corners_px) {
    score.corner_error = sheet_corner_error(*reported.sheet_corners_px, truth.sheet_corners_px);
    score.wrong_sheet = *score.corner_error > kWrongSheetDiagonalShare;
  }
  score.objects.resize(truth.objects.size());
  std::vector<std::vector<cv::Point2d>> silhouettes;
  for (size_t i = 0; i < truth.objects.size(); ++i) {
    const TrueObject& t = truth.objects[i];
    score.objects[i].scored = !t.truncated && t.visible_fraction >= kMinVisibleFraction;
    score.objects[i].flat = t.height_mm <= kFlatMaxHeightMm;
    silhouettes.push_back(t.silhouette_px);
  }
  if (!reported.sheet_found) return score;
  std::vector<cv::Point2d> centers;
  for (const ReportedObject& r : reported.objects) centers.push_back(r.center_px);
  const std::vector<int> owner = match_to_silhouettes(centers, silhouettes);
  for (size_t r = 0; r < owner.size(); ++r) {
    if (owner[r] < 0) {
      ++score.spurious;
      continue;
    }
    ObjectScore& o = score.objects[owner[r]];
    if (o.reports++ > 0) continue;
    const TrueObject& t = truth.objects[owner[r]];
    const ReportedObject& rep = reported.objects[r];
    o.error_mm = footprint_error_mm(rep.length_mm, rep.width_mm, t.length_mm, t.width_mm);
    std::tie(o.length_mm, o.width_mm) = long_short(rep.length_mm, rep.width_mm);
    const auto [tl, tw] = long_short(t.length_mm, t.width_mm);
    o.length_error_mm = std::abs(o.length_mm - tl);
    o.width_error_mm = std::abs(o.width_mm - tw);
    if (rep.height_mm) o.height_error_mm = std::abs(*rep.height_mm - t.height_mm);
    o.reported_shape = rep.shape;
  }
  return score;
}

}  // namespace camruler::eval
