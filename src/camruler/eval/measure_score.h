// Scoring one measured scene against its truth, by the rules of the mono_dev data set:
// - a scene whose sheet was not found counts as not found and its objects as unmatched;
// - a found sheet is wrong when a corner lies more than 1% of the sheet's diagonal off;
// - a report is matched to a true object by silhouette (silhouette_match.h);
// - objects cut by the image border or less than 95% visible are not scored;
// - error = mean of |length - L| and |width - W|, both sides sorted long/short;
// - "flat" means at most 2 mm tall.
//
//   SceneScore s = score_scene(truth, reported);
//   if (s.wrong_sheet) ...; for (const ObjectScore& o : s.objects) if (o.scored) use(o.error_mm);
#pragma once

#include "camruler/eval/measure_scene.h"

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace camruler::eval {

inline constexpr double kFlatMaxHeightMm = 2.0;
inline constexpr double kMinVisibleFraction = 0.95;
inline constexpr double kWrongSheetDiagonalShare = 0.01;

// Largest corner distance under the best correspondence of the two quadrilaterals (any starting
// corner, either direction), as a share of the true diagonal (corner 0 to corner 2).
double sheet_corner_error(const std::array<cv::Point2d, 4>& reported,
                          const std::array<cv::Point2d, 4>& truth);

// Mean absolute error of length and width, each pair sorted long side first.
double footprint_error_mm(double length_mm, double width_mm, double true_length_mm,
                          double true_width_mm);

struct ObjectScore {
  bool scored = false;  // fully in the image and at least 95% visible
  bool flat = false;
  int reports = 0;  // reports matched to this object (more than one: split)
  // Of the first matched report, in report order; NaN when unmatched.
  double error_mm = std::numeric_limits<double>::quiet_NaN();
  double length_mm = 0, width_mm = 0;              // that report, long side first
  double length_error_mm = 0, width_error_mm = 0;  // |error| of each side, sorted long/short
  std::optional<double> height_error_mm;           // |error| when the report gave a height
  std::string reported_shape;
};

struct SceneScore {
  bool sheet_found = false;
  std::optional<double> corner_error;  // share of the diagonal, when a sheet was found
  bool wrong_sheet = false;
  std::vector<ObjectScore> objects;  // one per true object, in the truth's order
  int spurious = 0;                  // reports inside no true silhouette
};

SceneScore score_scene(const TrueScene& truth, const ReportedScene& reported);

}  // namespace camruler::eval
