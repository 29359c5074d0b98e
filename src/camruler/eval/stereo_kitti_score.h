// Scoring the stereo matcher on KITTI object frames: each labelled object's true distance is the
// median depth of its labelled 3D box's visible surface (rays through the 2D box cast onto the
// 3D box, less those that hit another labelled box first; stereo/visible_surface.h), not its
// centre, which lies up to half a car behind. Tallied overall, per class, for the objects not
// largely hidden, and at KITTI's easy / moderate / hard levels (stereo/kitti_difficulty.h).
#pragma once

#include "camruler/eval/stereo_box3d_score.h"
#include "camruler/stereo/ncc_matcher.h"
#include "camruler/stereo/object_extent.h"
#include "camruler/stereo/visible_surface.h"

#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

namespace camruler::eval {

struct KittiObjectTruth {
  std::string type;  // Car, Van, Pedestrian, ...
  double truncated = 0;
  int occluded = 0;                  // 0 visible, 1 partly, 2 largely, 3 unknown
  cv::Rect2d box_in_left;            // pixels
  stereo::UprightBox box_in_camera;  // camera 2's frame, metres
};

struct KittiFrameTruth {
  std::string id;
  cv::Matx34d p2, p3;  // rectified projections of the left (2) and right (3) colour cameras
  std::vector<KittiObjectTruth> objects;

  double focal_px() const { return p2(0, 0); }
  double baseline_m() const { return (p2(0, 3) - p3(0, 3)) / p2(0, 0); }
};

struct KittiObjectScore {
  std::string frame, type;
  int occluded = 0;
  double truncated = 0, box_height_px = 0;
  double truth_m = 0, center_m = 0, estimate_m = 0, disparity = 0, score = 0;
  double truth_occluded_percent = 0;  // rays through the 2D box that hit another box first
  bool truth_hidden = false;          // no ray sees the box first: the truth is its hidden surface
  bool matched = false;
  std::string reason, matched_by;
  // The 3D extent from the disparity inside the box (stereo/object_extent.h), when measured.
  std::optional<stereo::ObjectExtent> extent;
  Box3dTruth box_truth;             // the labelled h, w, l (mm) and length axis
  double box_times_z_height_m = 0;  // the plain 2D box height x Z / f, beside the fitted one
};

// The objects of one frame with their matches (same order), measured with the pinhole model of
// the frame's f and baseline. Objects that no ray reaches have no truth: counted in
// *without_truth, not scored. extents (same order, may be empty): each object's 3D extent.
std::vector<KittiObjectScore> score_kitti_frame(
    const KittiFrameTruth& truth, const std::vector<stereo::StereoMatch>& matches,
    int* without_truth, const std::vector<std::optional<stereo::ObjectExtent>>& extents = {});

// The table of `camruler eval stereo --kitti`: per class, all, visible, KITTI's levels.
std::string kitti_summary_text(const std::vector<KittiObjectScore>& rows);
// One line per object (`--per-object`), with its header.
std::string kitti_per_object_text(const std::vector<KittiObjectScore>& rows);

}  // namespace camruler::eval
