#include "camruler/measure/box_object.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>

namespace camruler::measure {
namespace {

std::optional<double> parse_number(std::string_view text) {
  double value = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

// The homogeneous weight of an image point's image on the plane: its sign says on which side
// of the horizon the point is, and its ratio to another point's is their inverse depth ratio.
double plane_weight(const cv::Matx33d& sheet_from_image, const cv::Point2d& p) {
  return sheet_from_image(2, 0) * p.x + sheet_from_image(2, 1) * p.y + sheet_from_image(2, 2);
}

}  // namespace

cv::Point2d reference_centre_in_image(const SheetDetection& sheet) {
  if (sheet.is_disc || sheet.corners_in_image.size() != 4) return sheet.disc_center_in_image;
  const auto& c = sheet.corners_in_image;
  return (c[0] + c[1] + c[2] + c[3]) * 0.25;
}

std::optional<cv::Rect2d> parse_pixel_box(std::string_view text) {
  std::array<double, 4> v{};
  for (int i = 0; i < 4; ++i) {
    const size_t comma = i < 3 ? text.find(',') : text.size();
    if (comma == std::string_view::npos) return std::nullopt;
    auto n = parse_number(text.substr(0, comma));
    if (!n || std::abs(*n) > 1e6) return std::nullopt;
    v[i] = *n;
    text = i < 3 ? text.substr(comma + 1) : std::string_view();
  }
  if (!(v[2] > 0 && v[3] > 0)) return std::nullopt;
  return cv::Rect2d(v[0], v[1], v[2], v[3]);
}

std::string box_on_plane_problem(const cv::Rect2d& box, const PlaneHomography& sheet_from_image,
                                 const cv::Point2d& reference_point_in_image) {
  const cv::Matx33d& H = sheet_from_image.matrix();
  const double w_ref = plane_weight(H, reference_point_in_image);
  double nearest_ratio = 1e300;  // reference depth / corner depth, smallest over the corners
  for (const cv::Point2d& corner : {box.tl(), cv::Point2d(box.x + box.width, box.y), box.br(),
                                    cv::Point2d(box.x, box.y + box.height)})
    nearest_ratio = std::min(nearest_ratio, plane_weight(H, corner) / w_ref);
  if (!(nearest_ratio > 0))
    return "reaches beyond the horizon of the sheet's plane: draw it around an object lying on "
           "the same floor or table as the sheet";
  if (nearest_ratio < 1 / kMaxDepthRatio)
    return "reaches too far towards the horizon of the sheet's plane (over 5 times as far as the "
           "sheet), where sizes cannot be measured";
  return "";
}

std::vector<cv::Point2d> outline_in_box(const cv::Mat& bgr, const cv::Rect& box,
                                        const std::vector<cv::Point2d>& background_in_image) {
  const int pad = std::max(4, std::max(box.width, box.height) / 5);
  const cv::Rect roi =
      cv::Rect(box.x - pad, box.y - pad, box.width + 2 * pad, box.height + 2 * pad) &
      cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (roi.width < 8 || roi.height < 8) return {};
  const double s = std::min(1.0, 400.0 / std::max(roi.width, roi.height));
  cv::Mat patch;
  cv::resize(bgr(roi), patch, cv::Size(), s, s, cv::INTER_AREA);
  cv::Rect inner(cv::Point(int((box.x - roi.x) * s), int((box.y - roi.y) * s)),
                 cv::Size(std::max(2, int(box.width * s)), std::max(2, int(box.height * s))));
  inner &= cv::Rect(0, 0, patch.cols, patch.rows);
  // GrabCut needs background outside the rectangle: a box flush with the image edge on every
  // side leaves none, so the rectangle is shrunk by a pixel there.
  if (inner.width >= patch.cols - 1 && inner.height >= patch.rows - 1)
    inner = cv::Rect(1, 1, patch.cols - 2, patch.rows - 2);
  cv::Mat mask(patch.size(), CV_8U, cv::Scalar(cv::GC_BGD)), bgd, fgd;
  mask(inner).setTo(cv::GC_PR_FGD);
  if (background_in_image.size() >= 3) {
    std::vector<cv::Point> polygon;
    for (const auto& p : background_in_image)
      polygon.emplace_back(int(std::lround((p.x - roi.x + 0.5) * s - 0.5)),
                           int(std::lround((p.y - roi.y + 0.5) * s - 0.5)));
    cv::Mat known = cv::Mat::zeros(patch.size(), CV_8U);
    cv::fillConvexPoly(known, polygon, cv::Scalar(255));
    mask.setTo(cv::GC_PR_BGD, known & (mask == cv::GC_PR_FGD));
    mask.setTo(cv::GC_BGD, known);
  }
  if (cv::countNonZero(mask == cv::GC_PR_FGD) < 16) return {};
  try {
    cv::grabCut(patch, mask, inner, bgd, fgd, 5, cv::GC_INIT_WITH_MASK);
  } catch (const cv::Exception&) {
    return {};
  }
  cv::Mat fg = (mask == cv::GC_FGD) | (mask == cv::GC_PR_FGD);
  // Strips of floor between the object and the box's edge (or a sheet beside it) can join the
  // object's colour model: an opening at 1.5 % of the box cuts strips that thin off it.
  const int r = std::max(1, int(std::lround(0.015 * std::max(inner.width, inner.height))));
  cv::morphologyEx(fg, fg, cv::MORPH_OPEN,
                   cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1)));
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(fg, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  if (contours.empty()) return {};
  const auto& c = *std::max_element(
      contours.begin(), contours.end(),
      [](const auto& a, const auto& b) { return cv::contourArea(a) < cv::contourArea(b); });
  std::vector<cv::Point2d> out;
  for (const auto& p : c)
    out.emplace_back(roi.x + (p.x + 0.5) / s - 0.5, roi.y + (p.y + 0.5) / s - 0.5);
  return out;
}

std::variant<ObjectMeasurement, std::string> measure_object_in_box(const cv::Mat& bgr,
                                                                   const cv::Rect2d& box,
                                                                   const SheetDetection& sheet) {
  const PlaneHomography& sheet_from_image = sheet.sheet_from_image;
  const cv::Rect pixels(cv::Point(int(std::floor(box.x)), int(std::floor(box.y))),
                        cv::Point(int(std::ceil(box.br().x)), int(std::ceil(box.br().y))));
  // An object beside the sheet: the sheet is background (its white would otherwise pull the
  // floor between them into the object).
  std::vector<cv::Point2d> background;
  if (!sheet.is_disc &&
      cv::pointPolygonTest(
          std::vector<cv::Point2f>(sheet.corners_in_image.begin(), sheet.corners_in_image.end()),
          (box.tl() + box.br()) * 0.5, false) < 0)
    background.assign(sheet.corners_in_image.begin(), sheet.corners_in_image.end());
  const std::vector<cv::Point2d> contour = outline_in_box(bgr, pixels, background);
  std::vector<cv::Point2f> contour_f(contour.begin(), contour.end());
  if (contour.size() < 3 || cv::contourArea(contour_f) < 0.02 * pixels.area())
    return std::string(
        "has no object that stands out inside it: draw it around one object, with some of the "
        "floor or "
        "table around it");
  const PlaneHomography image_from_sheet = sheet_from_image.inverse();
  ObjectMeasurement o;
  o.contour_in_image = contour;
  o.outline_in_sheet = sheet_from_image.map(contour);
  o.metrics = compute_shape_metrics(o.outline_in_sheet);
  o.center_in_sheet = o.metrics.centroid_mm;
  o.center_in_image = image_from_sheet(o.center_in_sheet);
  o.bbox_in_image = cv::boundingRect(contour_f);
  o.touches_image_border = o.bbox_in_image.x <= 1 || o.bbox_in_image.y <= 1 ||
                           o.bbox_in_image.br().x >= bgr.cols - 2 ||
                           o.bbox_in_image.br().y >= bgr.rows - 2;
  // The outline comes from a mask at most 400 px across: a mask pixel, on the plane.
  const double mask_px = std::max(1.0, std::max(box.width, box.height) * 1.2 / 400.0);
  o.uncertainty_mm = mask_px / image_from_sheet.local_scale(o.center_in_sheet);
  return o;
}

}  // namespace camruler::measure
