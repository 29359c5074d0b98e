// Scoring of `camruler locate` reports against true boxes (M-Calib's Table 3): each true box is
// matched to the nearest unused located object (by its best centre: the cuboid's, else the
// corrected, else the naive) within a radius; the naive, ratio, uniform-shift, pose-corrected
// and cuboid centres' errors are summed, overall, for reliable objects and on / off the board.
//
//   LocateTally tally;
//   const LocateSceneScore score = score_locate_scene(report, truths);
//   tally.add(score, report);
//   std::printf("%.2f mm\n", tally.corrected_pose.mean_error());
#pragma once

#include "camruler/plane/locate.h"

#include <opencv2/core.hpp>

#include <optional>
#include <vector>

namespace camruler::eval {

// One true box: its footprint centre in camruler's plane frame (mm), its size, and whether it
// stands on the board's squares.
struct TrueBox {
  cv::Point2d center_mm;
  double length_mm = 0, width_mm = 0, height_mm = 0;
  bool on_board = true;
};

// A centre's error on the plane: absolute along x and y, and the distance (mm).
struct CentreError {
  double dx = 0, dy = 0, err = 0;
};
CentreError centre_error(const cv::Point2d& got, const cv::Point2d& want);

// Sums of errors: their means and the worst.
struct ErrorSum {
  double dx = 0, dy = 0, err = 0, worst = 0;
  int n = 0;
  void add(const CentreError& e);
  double mean_error() const;  // NaN when empty
};

// One true box's match and errors.
struct BoxScore {
  int object = -1;  // index into the report's objects; -1: missed
  CentreError naive, ratio;
  std::optional<CentreError> uniform, pose, cuboid;
  // |dL|, |dW| (the longer and shorter sides compared) and |dH| of the cuboid, mm.
  std::optional<CentreError> size;  // dx = |dL|, dy = |dW|, err = their mean
  std::optional<double> height_error_mm;
  bool reliable = true;
};

struct LocateSceneScore {
  std::vector<BoxScore> boxes;  // one per true box, in order
  std::vector<int> spurious;    // indices of located objects that match no true box
};

inline constexpr double kMatchRadiusMm = 40;

LocateSceneScore score_locate_scene(const plane::LocateReport& report,
                                    const std::vector<TrueBox>& truths,
                                    double match_radius_mm = kMatchRadiusMm);

// Table 3's rows summed over scenes, for all boxes and for those on / off the board.
struct LocateTally {
  ErrorSum naive, ratio, corrected, corrected_reliable, corrected_pose, cuboid, cuboid_reliable,
      pose_reliable, size_err, height_err;
  ErrorSum pose_on, pose_off, cuboid_on, cuboid_off;
  int truths = 0, truths_off = 0, missed = 0, spurious = 0, no_board = 0, unreliable = 0,
      scenes = 0;
  double locate_ms = 0;

  void add(const LocateSceneScore& score, const std::vector<TrueBox>& truths,
           const plane::LocateReport& report);
};

}  // namespace camruler::eval
