// SheetDetector: finds a reference of known size (paper sheet, card, any rectangle, or a disc) in
// a photo without any model, and returns the homography from image pixels to reference
// millimetres.
//
// Rectangles: a coarse bright-region candidate on a downscaled copy gives the four sides; each
// side is refined on the full-resolution image from sub-pixel gradient peaks sampled along it,
// robust line fits reject points where objects cover the edge, and corners are the line
// intersections (so a covered corner is still found). Portrait/landscape is resolved with the
// focal length implied by the quadrilateral, which holds at strong tilts where the apparent side
// lengths lie.
//
//   SheetDetectorOptions options;             // A4, confidence gate 0.60
//   SheetReport report = detect_sheet(bgr, options);
//   if (report.sheet) cv::Point2d p_mm = report.sheet->sheet_from_image(p_px);
#pragma once

#include "camruler/core/plane_homography.h"
#include "camruler/core/reference_spec.h"

#include <opencv2/core.hpp>

#include <array>
#include <optional>
#include <string>

namespace camruler::measure {

struct SheetDetectorOptions {
  ReferenceSpec reference;        // default A4
  double min_confidence = 0.60;   // the A4 paper's gate; below it no measurement is made
  int coarse_max_side_px = 1024;  // the candidate search runs on a copy at most this large
};

struct SheetDetection {
  // Corners in image pixels, numbered as in the sheet frame: 0:(0,0) 1:(short,0) 2:(short,long)
  // 3:(0,long). Sheet frame: x along the short side, y along the long side, mm.
  std::array<cv::Point2d, 4> corners_in_image;
  PlaneHomography sheet_from_image;  // image px -> sheet mm (identity-free: always set)
  // 0..1: how sure the detector is that all four corners are right (sheet_confidence.h says
  // what it is made of); independent of the resolution the detector runs at.
  double confidence = 0;
  // Its factors: support, straightness, contrast, shape, ambiguity (their product).
  std::array<double, 5> confidence_terms{};
  double edge_rms_px = 0;           // RMS distance of inlier edge points to their fitted sides
  double edge_inlier_fraction = 0;  // of sampled edge points, the fraction on the fitted sides
  std::optional<double> focal_px;   // focal length implied by the quadrilateral, if defined
  bool landscape_in_image = false;  // long side runs closer to the image's horizontal
  // Disc references: centre and radius in pixels (scale only, no perspective correction).
  bool is_disc = false;
  cv::Point2d disc_center_in_image;
  double disc_radius_px = 0;
};

enum class SheetFailure { kNone, kNotFound, kLowConfidence, kMultiple, kPartial };

struct SheetReport {
  std::optional<SheetDetection> sheet;  // set when failure == kNone
  SheetFailure failure = SheetFailure::kNotFound;
  std::string reason;                            // a sentence for the user when it failed
  std::optional<SheetDetection> best_candidate;  // the rejected best guess (low confidence)
};

SheetReport detect_sheet(const cv::Mat& bgr, const SheetDetectorOptions& options);

}  // namespace camruler::measure
