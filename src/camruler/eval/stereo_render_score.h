// Scoring the stereo matcher on rendered pairs with exact truth (synth-gt/1, mode "stereo"):
//   - distance against the front face's depth along the left camera's axis (the face most facing
//     the camera, which is what the disparity of the object's pixels sees);
//   - width and height against the front face's sides, only where the 2D box shows that face
//     alone: cylinders, and boxes turned less than kFaceOnDegrees from the camera (a box turned
//     further shows a side face beside it, which box-times-Z/f adds to the width).
// Objects without a result are counted and listed with their reason, never left out.
#pragma once

#include "camruler/eval/stereo_box3d_score.h"
#include "camruler/stereo/distance_model.h"
#include "camruler/stereo/ncc_matcher.h"
#include "camruler/stereo/object_extent.h"

#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

namespace camruler::eval {

// A box turned further than this shows one of its side faces beside the front one.
inline constexpr double kFaceOnDegrees = 15;

struct RenderObjectTruth {
  int id = -1;
  std::string label, shape;
  cv::Rect2d box;                                // left image, pixel-corner convention
  double z_mm = 0, width_mm = 0, height_mm = 0;  // the front face's
  bool size_scored = false;                      // the box shows the front face alone
  Box3dTruth box_truth;  // the whole object's dimensions and axis (0: not in the truth)
};

// Whether a shape ("box", "cylinder...") with its front face at this angle to the camera has
// its width and height scored.
bool render_size_scored(const std::string& shape, double front_face_cos_angle);

struct RenderObjectScore {
  std::string scene;
  RenderObjectTruth truth;
  stereo::StereoMatch match;
  std::optional<stereo::SizeEstimate> estimate;
  std::string reason;                          // why there is no estimate
  std::optional<stereo::ObjectExtent> extent;  // the 3D extent from the disparity in the box
};

// The objects of one scene with their matches and 3D extents (same order; extents may be
// empty) and the rig's pinhole model.
std::vector<RenderObjectScore> score_render_scene(
    const std::string& scene, const std::vector<RenderObjectTruth>& objects,
    const std::vector<stereo::StereoMatch>& matches, const stereo::DistanceModel& model,
    const std::vector<std::optional<stereo::ObjectExtent>>& extents = {});

std::string render_per_object_text(const std::vector<RenderObjectScore>& rows);  // with header
std::string render_summary_text(const std::vector<RenderObjectScore>& rows);

}  // namespace camruler::eval
