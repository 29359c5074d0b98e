// The three dimensions of an object with height on the sheet, from its silhouette alone and the
// camera's pose from the sheet: a box (length, width, height), a standing cylinder (a can, a
// jar, a lid: diameter and height) or a lying one (a pen, a roll: length and diameter). Each
// model is fitted to the silhouette (solid/cuboid_fit.h, solid/cylinder_fit.h) from starts made
// of the silhouette's footprint at a few heights; the model whose image matches best is taken.
// An object that none matches keeps its silhouette footprint, with an upper bound on its height
// (the silhouette's extent along the image of the plane's normal, as if its top stood straight
// above its nearest point).
//
//   auto solid = measure_solid(bgr, contour_px, sheet.sheet_from_image, camera, {});
//   if (solid) use(solid->length_mm, solid->width_mm, solid->height_mm);
#pragma once

#include "camruler/core/plane_homography.h"
#include "camruler/solid/posed_camera.h"

#include <opencv2/core.hpp>

#include <optional>
#include <string_view>
#include <vector>

namespace camruler::measure {

enum class SolidShape { kBox, kStandingCylinder, kLyingCylinder, kOther };
// "box", "cylinder_standing", "cylinder_lying", "other".
const char* solid_shape_name(SolidShape shape);
std::optional<SolidShape> parse_solid_shape(
    std::string_view name);  // the inverse of solid_shape_name

struct SolidMeasurement {
  SolidShape shape = SolidShape::kOther;
  // Box: length >= width, height. Standing cylinder: diameter, diameter, height. Lying cylinder:
  // length, diameter, diameter. Other: the silhouette footprint and the height's upper bound.
  double length_mm = 0, width_mm = 0, height_mm = 0;
  double diameter_mm = 0;           // cylinders
  double yaw_deg = 0;               // box / lying cylinder: length axis from the sheet's x axis
  cv::Point2d center_in_sheet;      // footprint centre, mm
  bool height_upper_bound = false;  // kOther: the height is at most this
  double rms_px = 0;                // of the model's image against the silhouette
  std::vector<cv::Point2d> footprint_in_sheet;               // mm, closed polygon
  std::vector<std::vector<cv::Point2d>> wireframe_in_image;  // px: polylines of the model
};

struct SolidFitOptions {
  // A model whose image is further than this from the silhouette (rms, as a share of the
  // silhouette's diagonal, and at least min_rms_px) does not describe the object.
  double max_rms_share = 0.012;
  double min_rms_px = 2.0;
  double min_height_mm = 2.0;  // a lower fitted height is flat: no solid reported
  double cap_share = 0.02;     // robust residual cap, as a share of the silhouette's diagonal
  // A solid is reported only when its rms is below this share of the best flat rectangle's or
  // ellipse's; seen from above (closer to the normal than oblique_deg) a box of any height looks
  // like a flat rectangle, so the bar is higher there.
  double flat_rms_ratio = 0.6;
  double oblique_flat_rms_ratio = 0.8;  // the same, in an oblique view
  double lying_flat_rms_ratio = 0.5;    // for a lying cylinder, in an oblique view
  double oblique_deg = 20;              // a view further than this from the normal is oblique
};

// `bgr`: the photo; `contour_in_image`: the object's silhouette in it (px); `camera`: the sheet's
// camera with the sheet's frame as plane (mm). nullopt when the object fits as flat.
std::optional<SolidMeasurement> measure_solid(const cv::Mat& bgr,
                                              const std::vector<cv::Point2d>& contour_in_image,
                                              const PlaneHomography& sheet_from_image,
                                              const solid::PosedCamera& camera,
                                              const SolidFitOptions& options);

// Each model's best fit to a silhouette and what a solid must beat: the two steps of
// measure_solid, apart so that a caller can see why an object is or is not a solid.
struct SolidCandidates {
  std::optional<SolidMeasurement> box, standing, lying;  // rms_px set; nullopt: no fit
  double flat_rms_px = 1e300;  // the best flat rounded rectangle's or ellipse's
  double max_rms_px = 0;       // a model further off does not describe the object
  double view_deg = 0;         // angle between the plane's normal and the ray to the object
};
SolidCandidates fit_solid_candidates(const cv::Mat& bgr,
                                     const std::vector<cv::Point2d>& contour_in_image,
                                     const PlaneHomography& sheet_from_image,
                                     const solid::PosedCamera& camera,
                                     const SolidFitOptions& options);
std::optional<SolidMeasurement> choose_solid(const SolidCandidates& candidates,
                                             const std::vector<cv::Point2d>& contour_in_image,
                                             const PlaneHomography& sheet_from_image,
                                             const solid::PosedCamera& camera,
                                             const SolidFitOptions& options);

// Height at most: the silhouette's extent along the image of the plane's normal, taken as rising
// straight above its point nearest the camera. nullopt when the camera gives no "up".
std::optional<double> height_upper_bound(const std::vector<cv::Point2d>& contour_in_image,
                                         const PlaneHomography& sheet_from_image,
                                         const solid::PosedCamera& camera);

}  // namespace camruler::measure
