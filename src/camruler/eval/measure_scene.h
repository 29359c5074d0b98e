// One scene as the measurement evaluation sees it: what is really there (TrueScene, from a
// renderer's ground truth) and what a measurement reported (ReportedScene). Both sides are plain
// data in image pixels and millimetres, so any renderer and any measuring path can be scored by
// the same rules (measure_score.h).
#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace camruler::eval {

struct TrueObject {
  std::string shape;                       // e.g. "box", "rounded_rect_prism", "disc"
  std::vector<cv::Point2d> silhouette_px;  // visible outline in the (distorted) image
  double length_mm = 0, width_mm = 0;      // what a perfect measurement reports (the footprint)
  double height_mm = 0;
  bool truncated = false;         // cut by the image border
  double visible_fraction = 1.0;  // share not hidden by other objects
};

struct TrueScene {
  std::string name;                               // image file name, for per-scene lines
  std::array<cv::Point2d, 4> sheet_corners_px{};  // in order around the sheet
  std::vector<TrueObject> objects;
  std::string texture = "unknown";   // table surface
  std::string lighting = "unknown";  // lighting condition
  double tilt_deg = 0;               // camera axis from straight down
};

struct ReportedObject {
  cv::Point2d center_px;
  double length_mm = 0, width_mm = 0;
  std::optional<double> height_mm;  // when the measurement gave one (a box, a cylinder)
  std::string shape;                // the measurement's 3D shape, "" for none
};

struct ReportedScene {
  bool sheet_found = false;  // a sheet accepted by the measurement (above its confidence gate)
  std::optional<std::array<cv::Point2d, 4>> sheet_corners_px;
  double confidence = 0;
  std::string message;  // why not found, when it was not
  std::vector<ReportedObject> objects;
};

}  // namespace camruler::eval
