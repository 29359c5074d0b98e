// Numbering a sheet's corners as the sheet frame does, 0:(0,0) 1:(short,0) 2:(short,long)
// 3:(0,long), by deciding which pair of sides is long from the rectangle a plausible camera sees
// (core/rectangle_in_perspective.h): at strong tilts the apparent side lengths lie.
#pragma once

#include "camruler/core/rectangle_in_perspective.h"
#include "camruler/measure/sheet_quad.h"

#include <opencv2/core.hpp>

#include <optional>

namespace camruler::measure {

struct OrientedSheet {
  ImageQuad corners;               // in sheet-frame order
  RectangleInPerspective fit;      // how well the quad is the reference rectangle in perspective
  std::optional<double> focal_px;  // the focal length the quad implies, when it is well defined
};

// Plausible focal lengths, px, as multiples of the image's longer side: from an ultra-wide phone
// camera (13 mm equivalent) to a 5x telephoto, with margin for cropped photos.
inline constexpr double kMinFocalPerSide = 0.35;
inline constexpr double kMaxFocalPerSide = 4.0;

// `quad`: clockwise. `aspect` >= 1. nullopt when the quad is degenerate.
std::optional<OrientedSheet> orient_sheet(const ImageQuad& quad, double aspect,
                                          const cv::Size& image_size);

}  // namespace camruler::measure
