// The measurement pipeline of `camruler measure`: find the reference, find the objects, measure
// them on the reference plane. Pure: takes a decoded image, returns a report; no files, no
// printing. The CLI, the web server and the evaluation all call measure_image().
//
//   MeasureOptions options;                 // A4, plane method
//   MeasureReport report = measure_image(bgr, options);
//   if (report.ok()) for (const ObjectMeasurement& o : report.objects) use(o.metrics.length_mm);
#pragma once

#include "camruler/core/reference_spec.h"
#include "camruler/core/shape_metrics.h"
#include "camruler/measure/sheet_detector.h"
#include "camruler/measure/solid_object.h"

#include <opencv2/core.hpp>

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace camruler::detect {
class Detector;
}

namespace camruler::measure {

enum class MeasureMethod {
  kPlane,  // default: perspective-correct, outlines mapped through the sheet homography
  kBbox,   // the A4 paper: axis-aligned boxes, per-axis Rx = W/W_p, Ry = H/H_p, Eq. 1 diagonal
};
const char* method_name(MeasureMethod method);
std::optional<MeasureMethod> parse_method(std::string_view name);  // the inverse of method_name

struct MeasureOptions {
  ReferenceSpec reference;  // default A4
  MeasureMethod method = MeasureMethod::kPlane;
  double min_confidence = 0.60;            // reference gate
  std::optional<double> object_height_mm;  // corrects the footprint of objects with height
  std::optional<double> focal_px;          // e.g. from EXIF; else estimated from the sheet
  bool measure_solids = true;              // fit boxes and cylinders to objects with height
  double min_object_area_mm2 = 15.0;       // smaller blobs are ignored as dirt
  // Boxes (photo px as measured, see photo_px_per_px) around objects on the reference's plane,
  // on or beside the sheet: each is segmented inside its box and measured (at most kMaxBoxes).
  std::vector<cv::Rect2d> object_boxes_in_image;
  // The sheet's corners given by the user (the web app's corner drag), numbered as in
  // SheetDetection::corners_in_image; when set, the sheet is not searched for.
  std::optional<std::array<cv::Point2d, 4>> sheet_corners_in_image;
  // Optional detector (not owned): when set, its boxes seed the object regions and a two-class
  // model may find the sheet; nullptr: model-free segmentation.
  detect::Detector* detector = nullptr;
  std::vector<std::string> reference_class_names{"A4_Sheet", "a4", "a4_sheet", "sheet", "paper"};
  // Photo pixels per pixel of the image measured (2 for a half-size decode): positions in
  // messages are written in the photo's pixels. Set by scale_option_pixels.
  double photo_px_per_px = 1.0;

  // The one check of every range above, shared by the CLI and the server: "" when the options
  // are usable, else one sentence naming the option and its range.
  std::string validate() const;
};

inline constexpr double kMaxObjectHeightMm = 2000.0;  // taller is not an object on a table
inline constexpr size_t kMaxBoxes = 16;
inline constexpr double kMinBoxSidePx = 8;  // in the photo's pixels
// Bounds on what a report holds, whatever the photo: the largest objects are kept, and longer
// outlines are thinned evenly (a few thousand points follow any outline to a fraction of a pixel).
inline constexpr size_t kMaxObjects = 500;
inline constexpr size_t kMaxOutlinePoints = 4000;

// Where an object's outline came from.
enum class ObjectSource {
  kSegmented,  // the model-free segmentation of the sheet
  kDetector,   // a detector's box (--model) beside the sheet
  kBox,        // a box the user drew (--box)
};
const char* object_source_name(ObjectSource source);
std::optional<ObjectSource> parse_object_source(
    std::string_view name);  // the inverse of object_source_name

struct ObjectMeasurement {
  int id = 0;                                 // 1-based, in reading order
  std::string label = "object";               // detector class name when a detector found it
  ShapeMetrics metrics;                       // in the reference plane, mm (sheet frame)
  double uncertainty_mm = 0;                  // 1-sigma estimate of length/width error
  std::vector<cv::Point2d> contour_in_image;  // px
  std::vector<cv::Point2d> outline_in_sheet;  // mm
  cv::Rect2d bbox_in_image;                   // px
  cv::Point2d center_in_image;                // px
  cv::Point2d center_in_sheet;                // mm
  bool overhangs_sheet = false;               // crosses the reference's edge
  bool has_height = false;                    // looks three-dimensional (shadow / shaded sides)
  bool height_corrected = false;              // footprint corrected with object_height_mm
  bool touches_image_border = false;          // may be cut off: dimensions are a lower bound
  double score = 1.0;                         // detector confidence, 1 for model-free
  ObjectSource source = ObjectSource::kSegmented;
  int box_index = 0;  // kBox: which of options.object_boxes_in_image, 1-based
  // An object with height measured in 3D (box, cylinder) or flagged as another shape with an
  // upper bound on its height; metrics and outline_in_sheet are then its footprint.
  std::optional<SolidMeasurement> solid;
  bool height_measured = false;  // solid's height is known (false: the focal length is not)
};

enum class MeasureFailure {
  kNone,
  kNoReference,
  kLowConfidence,
  kMultipleReferences,
  kPartialReference,
  kInvalidOptions,
  kAmbiguousReference,  // several candidates (coins) and nothing says which is the reference
  kInvalidBox,          // a box outside the photo, off the reference's plane, or empty
};

struct MeasureReport {
  MeasureFailure failure = MeasureFailure::kNone;
  std::string message;  // a sentence for the user when it failed
  MeasureMethod method = MeasureMethod::kPlane;
  ReferenceSpec reference;
  std::optional<SheetDetection> sheet;  // the reference found (also on low confidence)
  std::vector<ObjectMeasurement> objects;
  std::vector<std::string> notes;  // e.g. "disc reference: scale only"
  // Disc references: every disc that could be the reference (centre, diameter in px), so that a
  // user can pick one (ambiguous_reference) by its position.
  std::vector<std::pair<cv::Point2d, double>> discs_found;
  cv::Size image_size;
  bool image_truncated = false;    // the file ended early: what it held was measured (set by io)
  double mm_per_px_at_center = 0;  // local scale at the sheet centre
  bool ok() const { return failure == MeasureFailure::kNone; }
};

MeasureReport measure_image(const cv::Mat& bgr, const MeasureOptions& options);

// Re-expresses the pixel positions in `options` (given in the photo's pixels) for the photo
// decoded at `factor` times its size (0.5 for a half-size decode).
void scale_option_pixels(MeasureOptions& options, double factor);

// Re-expresses a report made on an image decoded at 1/`factor` size in the original image's
// pixels (corners, homography, contours, boxes, centres, image size). Millimetres are unchanged.
void scale_report_pixels(MeasureReport& report, double factor, cv::Size original_size);

}  // namespace camruler::measure
