#include "camruler/measure/detector_regions.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cctype>

namespace camruler::measure {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

bool is_reference(const std::string& name, const std::vector<std::string>& names) {
  for (const auto& n : names)
    if (lower(n) == lower(name)) return true;
  return false;
}

// The object's outline inside its box: GrabCut initialised with the box (the usual way of
// turning a detection into a mask), on a copy at most 400 px wide for speed.
std::vector<cv::Point2d> outline_in_box(const cv::Mat& bgr, const cv::Rect& box) {
  const int pad = std::max(4, std::max(box.width, box.height) / 10);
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
  cv::Mat mask, bgd, fgd;
  try {
    cv::grabCut(patch, mask, inner, bgd, fgd, 3, cv::GC_INIT_WITH_RECT);
  } catch (const cv::Exception&) {
    return {};
  }
  const cv::Mat fg = (mask == cv::GC_FGD) | (mask == cv::GC_PR_FGD);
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

}  // namespace

void apply_detections(const cv::Mat& bgr, const std::vector<detect::Detection>& detections,
                      const std::vector<std::string>& reference_class_names,
                      MeasureReport& report) {
  if (!report.sheet) return;
  const PlaneHomography& sheet_from_image = report.sheet->sheet_from_image;
  const PlaneHomography image_from_sheet = sheet_from_image.inverse();
  for (const auto& d : detections) {
    if (is_reference(d.class_name, reference_class_names)) continue;
    // A model-free outline whose centre lies in the box is this object: label it.
    ObjectMeasurement* inside = nullptr;
    for (auto& o : report.objects)
      if (d.box_in_image.contains(o.center_in_image) &&
          (!inside || o.metrics.area_mm2 > inside->metrics.area_mm2))
        inside = &o;
    if (inside) {
      inside->label = d.class_name;
      inside->score = d.score;
      continue;
    }
    const std::vector<cv::Point2d> contour = outline_in_box(bgr, cv::Rect(d.box_in_image));
    if (contour.size() < 3) continue;
    ObjectMeasurement o;
    o.label = d.class_name;
    o.score = d.score;
    o.contour_in_image = contour;
    o.outline_in_sheet = sheet_from_image.map(contour);
    o.metrics = compute_shape_metrics(o.outline_in_sheet);
    o.center_in_sheet = o.metrics.centroid_mm;
    o.center_in_image = image_from_sheet(o.center_in_sheet);
    o.bbox_in_image = d.box_in_image;
    o.overhangs_sheet = true;  // off the paper, on the plane it lies on
    o.uncertainty_mm = 1.0 / image_from_sheet.local_scale(o.center_in_sheet);  // about a pixel
    report.objects.push_back(std::move(o));
  }
  for (size_t i = 0; i < report.objects.size(); ++i) report.objects[i].id = int(i) + 1;
}

}  // namespace camruler::measure
