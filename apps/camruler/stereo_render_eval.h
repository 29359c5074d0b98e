// `camruler eval stereo --renders DIR`: stereo pairs of an independent renderer with exact truth
// (schema synth-gt/1, mode "stereo": NNNN.json beside the left and right JPEGs, a rectified rig
// with K and the baseline). The objects' true left boxes are the detections; every object is
// matched and measured with the pinhole model of the rig and scored (eval/stereo_render_score.h).
#pragma once

#include "camruler/stereo/ncc_matcher.h"

#include <string>

namespace camruler::app {

// Exit code: 0, kExitInput when DIR holds no readable stereo truth.
int eval_stereo_renders(const std::string& dir, const stereo::MatchOptions& match, bool per_object);

}  // namespace camruler::app
