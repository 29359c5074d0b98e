#include "camruler/measure/measure_pipeline.h"

#include "camruler/core/enum_names.h"

#include "camruler/core/camera_from_homography.h"
#include "camruler/detect/detector.h"
#include "camruler/measure/box_object.h"
#include "camruler/measure/detector_regions.h"
#include "camruler/measure/disc_reference.h"
#include "camruler/measure/footprint_correction.h"
#include "camruler/measure/object_segmenter.h"
#include "camruler/solid/metric_plane_camera.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace camruler::measure {
namespace {

// Focal length assumed without EXIF or a tilted sheet, as a share of the image's long side (a
// phone's main camera is 0.75-0.9).
constexpr double kAssumedFocalShare = 0.9;

MeasureFailure to_measure_failure(SheetFailure f) {
  switch (f) {
    case SheetFailure::kNone:
      return MeasureFailure::kNone;
    case SheetFailure::kNotFound:
      return MeasureFailure::kNoReference;
    case SheetFailure::kLowConfidence:
      return MeasureFailure::kLowConfidence;
    case SheetFailure::kMultiple:
      return MeasureFailure::kMultipleReferences;
    case SheetFailure::kPartial:
      return MeasureFailure::kPartialReference;
  }
  return MeasureFailure::kNoReference;
}

std::vector<cv::Point2d> to_image(const std::vector<cv::Point2d>& outline_in_sheet,
                                  const PlaneHomography& image_from_sheet) {
  return image_from_sheet.map(outline_in_sheet);
}

// The A4 paper's method: scale factors from the sheet's axis-aligned pixel box, one per axis.
void apply_bbox_method(const SheetDetection& sheet, const ReferenceSpec& ref,
                       ObjectMeasurement& o) {
  std::vector<cv::Point2f> corners(sheet.corners_in_image.begin(), sheet.corners_in_image.end());
  const cv::Rect2f sheet_box = cv::boundingRect(corners);
  const bool landscape = sheet_box.width > sheet_box.height;
  const double rx = (landscape ? ref.long_mm : ref.short_mm) / sheet_box.width;
  const double ry = (landscape ? ref.short_mm : ref.long_mm) / sheet_box.height;
  const double w = o.bbox_in_image.width * rx, h = o.bbox_in_image.height * ry;
  std::vector<cv::Point2d> scaled;
  for (const auto& p : o.contour_in_image) scaled.emplace_back(p.x * rx, p.y * ry);
  const cv::Point2d centroid = o.metrics.centroid_mm;
  o.metrics = compute_shape_metrics(scaled);
  o.metrics.extent_x_mm = w;
  o.metrics.extent_y_mm = h;
  o.metrics.length_mm = std::max(w, h);
  o.metrics.width_mm = std::min(w, h);
  o.metrics.angle_deg = w >= h ? 0.0 : 90.0;
  o.metrics.diagonal_mm = box_diagonal(w, h);  // Eq. 1
  o.metrics.centroid_mm = centroid;
}

// 1-sigma size uncertainty: edge localisation (a third of a source pixel on each side) and the
// scale error from the sheet's fitted edges.
double size_uncertainty(const ObjectMeasurement& o, const SheetDetection& sheet,
                        const ReferenceSpec& ref, double mm_per_px) {
  const double edge = 0.33 * mm_per_px * std::sqrt(2.0);
  const double side_px = ref.long_mm / mm_per_px;
  const double scale_rel = std::max(sheet.edge_rms_px, 0.15) * std::sqrt(2.0) / side_px;
  const double scale = scale_rel * o.metrics.length_mm;
  return std::sqrt(edge * edge + scale * scale);
}

// GrabCut and k-means draw from OpenCV's per-thread generator, whose state depends on what that
// thread measured before: one fixed state per measurement (restored after it) gives the same
// answer in any thread, in any order, with any number of jobs.
class FixedRandomState {
 public:
  FixedRandomState() : saved_(cv::theRNG().state) { cv::theRNG().state = kState; }
  ~FixedRandomState() { cv::theRNG().state = saved_; }
  FixedRandomState(const FixedRandomState&) = delete;
  FixedRandomState& operator=(const FixedRandomState&) = delete;

 private:
  static constexpr uint64_t kState = 0xffffffffu;  // OpenCV's own initial state
  uint64_t saved_;
};

std::string pixel_box_text(const cv::Rect2d& box, double scale) {
  const auto n = [&](double v) { return std::to_string(long(std::lround(v * scale))); };
  return n(box.x) + "," + n(box.y) + "," + n(box.width) + "," + n(box.height);
}

bool outline_leaves_sheet(const std::vector<cv::Point2d>& outline, const ReferenceSpec& ref) {
  for (const auto& p : outline)
    if (p.x < 0 || p.y < 0 || p.x > ref.short_mm || p.y > ref.long_mm) return true;
  return false;
}

// The user's boxes, each segmented and measured on the reference's plane; a model-free outline
// whose centre lies in a box is replaced by the box's object. False (and the report failed) for a
// box outside the photo, off the plane or with nothing in it.
bool add_boxed_objects(const cv::Mat& bgr, const MeasureOptions& options, MeasureReport& report) {
  const SheetDetection& sheet = *report.sheet;
  const cv::Point2d reference_point = reference_centre_in_image(sheet);
  const double tolerance = 0.5 / options.photo_px_per_px;
  for (size_t i = 0; i < options.object_boxes_in_image.size(); ++i) {
    const cv::Rect2d& box = options.object_boxes_in_image[i];
    const std::string name =
        "box " + std::to_string(i + 1) + " (" + pixel_box_text(box, options.photo_px_per_px) + ")";
    const auto fail = [&](const std::string& why) {
      report.failure = MeasureFailure::kInvalidBox;
      report.message = name + " " + why;
      report.objects.clear();
      return false;
    };
    if (box.x < -tolerance || box.y < -tolerance || box.br().x > bgr.cols + tolerance ||
        box.br().y > bgr.rows + tolerance)
      return fail(
          "lies outside the photo (" +
          pixel_box_text({0, 0, double(bgr.cols), double(bgr.rows)}, options.photo_px_per_px)
              .substr(4) +
          " px): give X,Y,W,H inside it");
    if (std::string problem = box_on_plane_problem(box, sheet.sheet_from_image, reference_point);
        !problem.empty())
      return fail(problem);
    auto measured = measure_object_in_box(bgr, box, sheet);
    if (auto* why = std::get_if<std::string>(&measured)) return fail(*why);
    ObjectMeasurement o = std::get<ObjectMeasurement>(std::move(measured));
    o.source = ObjectSource::kBox;
    o.box_index = int(i) + 1;
    o.overhangs_sheet =
        !sheet.is_disc && outline_leaves_sheet(o.outline_in_sheet, report.reference);
    std::erase_if(report.objects, [&](const ObjectMeasurement& other) {
      return other.source == ObjectSource::kSegmented && box.contains(other.center_in_image);
    });
    report.objects.push_back(std::move(o));
  }
  return true;
}

// The sheet where the user put its corners: a homography from the four, no search.
SheetDetection sheet_from_given_corners(const std::array<cv::Point2d, 4>& corners,
                                        const ReferenceSpec& ref) {
  SheetDetection sheet;
  sheet.corners_in_image = corners;
  const std::vector<cv::Point2f> from(corners.begin(), corners.end());
  const std::vector<cv::Point2f> to{{0, 0},
                                    {float(ref.short_mm), 0},
                                    {float(ref.short_mm), float(ref.long_mm)},
                                    {0, float(ref.long_mm)}};
  sheet.sheet_from_image = PlaneHomography(cv::Matx33d(cv::getPerspectiveTransform(from, to)));
  sheet.confidence = 1.0;   // the user's own corners
  sheet.edge_rms_px = 1.0;  // a dragged corner is good to about a pixel
  sheet.edge_inlier_fraction = 1.0;
  const cv::Point2d long_side = corners[3] - corners[0];
  sheet.landscape_in_image = std::abs(long_side.x) > std::abs(long_side.y);
  return sheet;
}

solid::PosedCamera sheet_camera(const Rigid3d& pose, const cv::Matx33d& K) {
  return {K,
          pose.rotation,
          pose.translation,
          {},
          solid::camera_side_sign(pose.rotation, pose.translation)};
}

// The object's 3D shape from its silhouette: a box or a cylinder replaces its footprint by the
// model's; another shape keeps it, with an upper bound on its height.
void measure_in_3d(const cv::Mat& bgr, ObjectMeasurement& o, const SheetDetection& sheet,
                   const solid::PosedCamera& camera, bool focal_known) {
  auto solid = measure_solid(bgr, o.contour_in_image, sheet.sheet_from_image, camera, {});
  if (!solid) return;
  o.height_measured = focal_known;
  if (solid->shape != SolidShape::kOther) {
    o.outline_in_sheet = solid->footprint_in_sheet;
    o.metrics = compute_shape_metrics(o.outline_in_sheet);
    o.metrics.length_mm = solid->length_mm;
    o.metrics.width_mm = solid->width_mm;
  }
  o.solid = std::move(solid);
}

void add_solid_notes(MeasureReport& report) {
  bool unmeasured = false, bounded = false;
  for (const auto& o : report.objects) {
    unmeasured |= o.solid && !o.height_measured;
    bounded |= o.solid && o.solid->shape == SolidShape::kOther;
  }
  if (unmeasured)
    report.notes.push_back(
        "the sheet is seen nearly straight from above and the photo has no focal length: the "
        "height of objects cannot be measured from this photo (their footprint can); take one "
        "at 20-40 degrees from straight down");
  if (bounded)
    report.notes.push_back(
        "objects of shape \"other\" are neither box nor cylinder: their size is the silhouette "
        "footprint and their height an upper bound");
}

// Every point `stride`-th point, so that at most `limit` remain.
void thin_evenly(std::vector<cv::Point2d>& points, size_t limit) {
  if (points.size() <= limit) return;
  const size_t stride = (points.size() + limit - 1) / limit;
  size_t kept = 0;
  for (size_t i = 0; i < points.size(); i += stride) points[kept++] = points[i];
  points.resize(kept);
}

// Keeps a report within kMaxObjects objects and kMaxOutlinePoints points per outline.
void bound_report(MeasureReport& report) {
  if (report.objects.size() > kMaxObjects) {
    std::stable_sort(
        report.objects.begin(), report.objects.end(),
        [](const auto& a, const auto& b) { return a.metrics.area_mm2 > b.metrics.area_mm2; });
    report.notes.push_back(std::to_string(report.objects.size()) +
                           " objects were found: only the " + std::to_string(kMaxObjects) +
                           " largest are reported");
    report.objects.resize(kMaxObjects);
  }
  for (auto& o : report.objects) {
    thin_evenly(o.contour_in_image, kMaxOutlinePoints);
    thin_evenly(o.outline_in_sheet, kMaxOutlinePoints);
  }
}

// Reading order on the sheet: top to bottom in 20 mm bands, then left to right; ids from 1.
void number_in_reading_order(std::vector<ObjectMeasurement>& objects) {
  std::sort(objects.begin(), objects.end(), [](const auto& a, const auto& b) {
    const int ba = int(a.center_in_sheet.y / 20), bb = int(b.center_in_sheet.y / 20);
    return ba != bb ? ba < bb : a.center_in_sheet.x < b.center_in_sheet.x;
  });
  for (size_t i = 0; i < objects.size(); ++i) objects[i].id = int(i) + 1;
}

}  // namespace

const char* object_source_name(ObjectSource source) {
  switch (source) {
    case ObjectSource::kSegmented:
      return "segmented";
    case ObjectSource::kDetector:
      return "detector";
    case ObjectSource::kBox:
      return "box";
  }
  return "segmented";
}

std::optional<ObjectSource> parse_object_source(std::string_view name) {
  constexpr ObjectSource kAll[] = {ObjectSource::kSegmented, ObjectSource::kDetector,
                                   ObjectSource::kBox};
  return parse_by_name(name, kAll, object_source_name);
}

void scale_option_pixels(MeasureOptions& options, double factor) {
  options.photo_px_per_px /= factor;
  options.reference.disc_at_x_px *= factor;
  options.reference.disc_at_y_px *= factor;
  if (options.sheet_corners_in_image)
    for (auto& c : *options.sheet_corners_in_image) c *= factor;
  for (auto& box : options.object_boxes_in_image)
    box = cv::Rect2d(box.x * factor, box.y * factor, box.width * factor, box.height * factor);
}

void scale_report_pixels(MeasureReport& report, double factor, cv::Size original_size) {
  report.image_size = original_size;
  if (factor == 1.0) return;
  report.mm_per_px_at_center /= factor;
  if (report.sheet) {
    SheetDetection& s = *report.sheet;
    for (auto& c : s.corners_in_image) c *= factor;
    // sheet_from_original = sheet_from_decoded * decoded_from_original.
    const cv::Matx33d decoded_from_original(1.0 / factor, 0, 0, 0, 1.0 / factor, 0, 0, 0, 1);
    s.sheet_from_image = PlaneHomography(s.sheet_from_image.matrix() * decoded_from_original);
    s.disc_center_in_image *= factor;
    s.disc_radius_px *= factor;
    s.edge_rms_px *= factor;
    if (s.focal_px) *s.focal_px *= factor;
  }
  for (auto& [centre, diameter] : report.discs_found) {
    centre *= factor;
    diameter *= factor;
  }
  for (auto& o : report.objects) {
    for (auto& p : o.contour_in_image) p *= factor;
    o.bbox_in_image = cv::Rect2d(o.bbox_in_image.x * factor, o.bbox_in_image.y * factor,
                                 o.bbox_in_image.width * factor, o.bbox_in_image.height * factor);
    o.center_in_image *= factor;
    if (o.solid)
      for (auto& line : o.solid->wireframe_in_image)
        for (auto& p : line) p *= factor;
  }
}

std::string MeasureOptions::validate() const {
  if (!(min_confidence >= 0 && min_confidence <= 1))
    return "the confidence gate must be between 0 and 1";
  if (object_height_mm && !(*object_height_mm > 0 && *object_height_mm <= kMaxObjectHeightMm))
    return "the object height must be between 0 and 2000 mm";
  if (focal_px && !(*focal_px > 0 && std::isfinite(*focal_px)))
    return "the focal length in pixels must be positive";
  if (!(min_object_area_mm2 >= 0 && std::isfinite(min_object_area_mm2)))
    return "the smallest object area must be zero or more";
  if (sheet_corners_in_image) {
    std::vector<cv::Point2f> quad(sheet_corners_in_image->begin(), sheet_corners_in_image->end());
    for (const auto& p : quad)
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || std::abs(p.x) > 1e6 || std::abs(p.y) > 1e6)
        return "the sheet's corners must be pixel positions";
    if (!cv::isContourConvex(quad) ||
        cv::contourArea(quad) < 400 / (photo_px_per_px * photo_px_per_px))
      return "the sheet's four corners must enclose a convex area of at least 20 x 20 px, in order "
             "around the sheet";
    if (reference.is_disc()) return "corners can only be given for a rectangular reference";
  }
  if (object_boxes_in_image.size() > kMaxBoxes)
    return "at most " + std::to_string(kMaxBoxes) + " boxes can be measured in one photo";
  for (size_t i = 0; i < object_boxes_in_image.size(); ++i) {
    const cv::Rect2d& b = object_boxes_in_image[i];
    const double min_side = kMinBoxSidePx / photo_px_per_px;
    if (!(b.width >= min_side && b.height >= min_side) ||
        !std::isfinite(b.x + b.y + b.width + b.height))
      return "box " + std::to_string(i + 1) +
             " is degenerate: its width and height must be at least " +
             std::to_string(int(kMinBoxSidePx)) + " px";
  }
  return "";
}

const char* method_name(MeasureMethod method) {
  return method == MeasureMethod::kBbox ? "bbox" : "plane";
}

std::optional<MeasureMethod> parse_method(std::string_view name) {
  constexpr MeasureMethod kAll[] = {MeasureMethod::kPlane, MeasureMethod::kBbox};
  return parse_by_name(name, kAll, method_name);
}

MeasureReport measure_image(const cv::Mat& bgr, const MeasureOptions& options) {
  const FixedRandomState fixed_random_state;
  MeasureReport report;
  report.method = options.method;
  report.reference = options.reference;
  report.image_size = bgr.size();
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    report.failure = MeasureFailure::kInvalidOptions;
    report.message = "the image is empty or not a 3-channel colour image";
    return report;
  }
  if (std::string invalid = options.validate(); !invalid.empty()) {
    report.failure = MeasureFailure::kInvalidOptions;
    report.message = std::move(invalid);
    return report;
  }
  if (options.reference.is_disc()) {  // scale only
    report = measure_with_disc(bgr, options);
    if (report.ok() && add_boxed_objects(bgr, options, report)) {
      bound_report(report);
      number_in_reading_order(report.objects);
    }
    return report;
  }
  SheetDetectorOptions sheet_options;
  sheet_options.reference = options.reference;
  sheet_options.min_confidence = options.min_confidence;
  SheetReport sheet_report;
  if (options.sheet_corners_in_image) {
    sheet_report.sheet =
        sheet_from_given_corners(*options.sheet_corners_in_image, options.reference);
    sheet_report.failure = SheetFailure::kNone;
    report.notes.push_back("the sheet's corners were given by the user, not found in the photo");
  } else {
    sheet_report = detect_sheet(bgr, sheet_options);
  }
  report.sheet = sheet_report.sheet ? sheet_report.sheet : sheet_report.best_candidate;
  if (!sheet_report.sheet) {
    report.failure = to_measure_failure(sheet_report.failure);
    report.message = sheet_report.reason;
    return report;
  }
  const SheetDetection& sheet = *sheet_report.sheet;
  const PlaneHomography image_from_sheet = sheet.sheet_from_image.inverse();
  const cv::Point2d sheet_centre(options.reference.short_mm / 2, options.reference.long_mm / 2);
  report.mm_per_px_at_center = 1.0 / image_from_sheet.local_scale(sheet_centre);

  SegmenterOptions seg;
  seg.min_object_area_mm2 = options.min_object_area_mm2;
  std::vector<SegmentedObject> segmented =
      segment_objects(bgr, sheet.sheet_from_image, options.reference, seg);

  // Camera for the height correction and the solid fits: focal from the user (EXIF), else from
  // the sheet; without either, an assumed one (footprints hold, heights do not).
  const cv::Point2d principal(bgr.cols / 2.0, bgr.rows / 2.0);
  std::optional<double> known_focal = options.focal_px ? options.focal_px : sheet.focal_px;
  if (!known_focal)
    if (auto f = solid::focal_from_metric_homography(image_from_sheet.matrix(), principal))
      known_focal = f->focal_px;
  const double focal = known_focal.value_or(kAssumedFocalShare * std::max(bgr.cols, bgr.rows));
  const cv::Matx33d K(focal, 0, principal.x, 0, focal, principal.y, 0, 0, 1);
  const std::optional<Rigid3d> pose = pose_from_homography(image_from_sheet.matrix(), K);
  if (options.object_height_mm && !known_focal)
    report.notes.push_back(
        "focal length unknown (sheet seen nearly straight on, no EXIF): assumed 0.9 x image "
        "width "
        "for the height correction; the correction is small in such views");

  for (SegmentedObject& s : segmented) {
    ObjectMeasurement o;
    o.outline_in_sheet = s.outline_in_sheet;
    o.contour_in_image = to_image(s.outline_in_sheet, image_from_sheet);
    o.overhangs_sheet = s.overhangs_sheet;
    o.has_height = s.shadow_fraction > 0.05 || s.shading_spread > 0.3;
    std::vector<cv::Point2f> cf(o.contour_in_image.begin(), o.contour_in_image.end());
    o.bbox_in_image = cv::boundingRect(cf);
    o.touches_image_border = o.bbox_in_image.x <= 1 || o.bbox_in_image.y <= 1 ||
                             o.bbox_in_image.br().x >= bgr.cols - 2 ||
                             o.bbox_in_image.br().y >= bgr.rows - 2;
    if (options.object_height_mm && pose && options.method == MeasureMethod::kPlane) {
      o.outline_in_sheet = correct_footprint(o.contour_in_image, sheet.sheet_from_image, *pose, K,
                                             *options.object_height_mm);
      o.height_corrected = true;
    }
    o.metrics = compute_shape_metrics(o.outline_in_sheet);
    if (o.has_height && !o.height_corrected && pose && options.measure_solids &&
        options.method == MeasureMethod::kPlane)
      measure_in_3d(bgr, o, sheet, sheet_camera(*pose, K), known_focal.has_value());
    o.center_in_sheet = o.metrics.centroid_mm;
    o.center_in_image = image_from_sheet(o.center_in_sheet);
    if (options.method == MeasureMethod::kBbox) apply_bbox_method(sheet, options.reference, o);
    const double mm_per_px = 1.0 / image_from_sheet.local_scale(o.center_in_sheet);
    o.uncertainty_mm = size_uncertainty(o, sheet, options.reference, mm_per_px);
    if (o.metrics.area_mm2 < options.min_object_area_mm2) continue;
    report.objects.push_back(std::move(o));
  }
  // A detector labels the outlines it recognises and adds the objects beside the sheet.
  if (options.detector)
    apply_detections(bgr, options.detector->detect(bgr), options.reference_class_names, report);
  if (!add_boxed_objects(bgr, options, report)) return report;
  bound_report(report);
  number_in_reading_order(report.objects);
  if (options.method == MeasureMethod::kBbox)
    report.notes.push_back(
        "bbox method (the A4 paper): axis-aligned boxes and per-axis scale "
        "factors; valid only for a sheet square to the image, seen from above");
  add_solid_notes(report);
  bool any_height = false;
  for (const auto& o : report.objects)
    any_height |= o.has_height && !o.height_corrected && !o.solid;
  if (any_height)
    report.notes.push_back(
        "objects flagged has_height look three-dimensional: their size is the "
        "silhouette footprint, too large; give --object-height MM to correct it");
  return report;
}

}  // namespace camruler::measure
