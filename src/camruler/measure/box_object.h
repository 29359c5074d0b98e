// An object the user boxed in the photo (`--box X,Y,W,H`), or a detector's box beside the sheet:
// its outline is segmented inside the box with GrabCut and measured on the reference's plane
// through the sheet homography, so it may lie off the paper (a foot beside the sheet on the
// floor, the classic shoe-size photo) as long as it lies on the same plane.
//
//   auto box = parse_pixel_box("1200,2400,900,1400");
//   auto object = measure_object_in_box(bgr, *box, report.sheet->sheet_from_image);
//   if (auto* o = std::get_if<ObjectMeasurement>(&object)) use(o->metrics.length_mm);
#pragma once

#include "camruler/core/plane_homography.h"
#include "camruler/measure/measure_pipeline.h"

#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace camruler::measure {

// A box point at most this many times as far from the camera as the sheet's centre: beyond it,
// near the horizon of the plane, one pixel spans more millimetres than any outline can be trusted
// with (and past the horizon there is no plane at all).
inline constexpr double kMaxDepthRatio = 5.0;

// The sheet's centre (the disc's, for a coin) in the image: where the plane is known best.
cv::Point2d reference_centre_in_image(const SheetDetection& sheet);

// "X,Y,W,H" in pixels (numbers, W and H positive); nullopt otherwise.
std::optional<cv::Rect2d> parse_pixel_box(std::string_view text);

// "" when every point of `box` lies on the plane in front of the camera, within kMaxDepthRatio
// of the depth at `reference_point_in_image`; else a sentence saying why not.
std::string box_on_plane_problem(const cv::Rect2d& box, const PlaneHomography& sheet_from_image,
                                 const cv::Point2d& reference_point_in_image);

// The object's outline inside `box` (image px): GrabCut initialised with the box (the usual way of
// turning a box into a mask), on a copy at most 400 px wide for speed; the largest region it keeps.
// Empty when nothing stands out. Draws from cv::theRNG(): seed it for a reproducible answer.
// `background_in_image`: a convex polygon known not to be the object (the sheet), or empty.
std::vector<cv::Point2d> outline_in_box(const cv::Mat& bgr, const cv::Rect& box,
                                        const std::vector<cv::Point2d>& background_in_image = {});

// The boxed object measured on the plane of the sheet (mm), or a sentence saying why it could
// not be. A box whose centre lies off the sheet treats the sheet as background. Does not check
// the box against the image or the plane (the callers do).
std::variant<ObjectMeasurement, std::string> measure_object_in_box(const cv::Mat& bgr,
                                                                   const cv::Rect2d& box,
                                                                   const SheetDetection& sheet);

}  // namespace camruler::measure
