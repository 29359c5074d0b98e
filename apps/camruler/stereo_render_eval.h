// `camruler eval stereo --renders DIR`: stereo pairs of an independent renderer with exact truth
// (schema synth-gt/1, mode "stereo": NNNN.json beside the left and right JPEGs, a rectified rig
// with K and the baseline). The objects' true left boxes are the detections; every object is
// matched and measured with the pinhole model of the rig, and scored:
//   - distance against the front face's depth along the left camera's axis (front_face.Z_left_mm:
//     the face most facing the camera, which is what the disparity of the object's pixels sees);
//   - width and height against the front face's sides, only where the 2D box shows that face
//     alone: cylinders, and boxes turned less than kFaceOnDegrees from the camera (a box turned
//     further shows a side face beside it, which box-times-Z/f adds to the width).
// Objects without a result are counted and listed with their reason, never left out.
#pragma once

#include "camruler/stereo/ncc_matcher.h"

#include <string>

namespace camruler::app {

// Exit code: 0, kExitInput when DIR holds no readable stereo truth.
int eval_stereo_renders(const std::string& dir, const stereo::MatchOptions& match, bool per_object);

}  // namespace camruler::app
