// ObjectSegmenter: outlines of the objects lying on (or across the edge of) a detected sheet, in
// sheet millimetres.
//
// Coarse pass: the sheet and a margin around it are warped to 2 px/mm; each pixel is compared
// with the expected bare-paper colour (PaperIllumination), which removes light gradients, tints
// and soft shadows (a shadow darkens paper without changing its chromaticity and is weaker than
// an object). Fine pass: each object's region is warped again at about the photo's own
// resolution and thresholded halfway between paper and the object's own level, so that blur
// does not bias its size; outlines are placed on the pixel boundary (half a pixel out).
// Objects crossing the sheet's edge are grown onto the table by GrabCut, seeded with the part on
// the paper.
#pragma once

#include "camruler/core/plane_homography.h"
#include "camruler/core/reference_spec.h"

#include <opencv2/core.hpp>

#include <vector>

namespace camruler::measure {

struct SegmenterOptions {
  double coarse_px_per_mm = 2.0;
  double max_fine_px_per_mm = 8.0;  // 0.125 mm pixels; sub-pixel outlines do the rest
  double min_object_area_mm2 = 15.0;
  double margin_mm = 40.0;         // around the sheet, for objects that overhang its edge
  double object_threshold = 0.28;  // coarse "unlike paper" level that marks an object
};

struct SegmentedObject {
  std::vector<cv::Point2d> outline_in_sheet;  // mm, closed polygon
  bool overhangs_sheet = false;
  double shadow_fraction = 0;  // paper-coloured darkening around it, relative to its area
  double shading_spread = 0;   // spread of brightness inside it (shaded faces of a 3D object)
  double px_per_mm_fine = 0;   // resolution of the fine pass
};

std::vector<SegmentedObject> segment_objects(const cv::Mat& bgr,
                                             const PlaneHomography& sheet_from_image,
                                             const ReferenceSpec& reference,
                                             const SegmenterOptions& options);

}  // namespace camruler::measure
