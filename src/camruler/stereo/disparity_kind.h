// Which of a match's two disparities feeds the distance model: the sub-pixel shift of the match,
// or the paper's |x_min_left - x_min_right| at the integer peak (ncc_matcher.h).
#pragma once

#include "camruler/stereo/ncc_matcher.h"

#include <optional>
#include <string>

namespace camruler::stereo {

enum class DisparityKind { kSubpixel, kPaper };
const char* disparity_kind_name(DisparityKind kind);  // "subpixel" or "paper"
std::optional<DisparityKind> parse_disparity_kind(const std::string& name);

// The disparity of `match` of that kind, in px (NaN when unmatched).
double disparity_of(const StereoMatch& match, DisparityKind kind);

}  // namespace camruler::stereo
