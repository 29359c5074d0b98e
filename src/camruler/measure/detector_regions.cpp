#include "camruler/measure/detector_regions.h"

#include "camruler/measure/box_object.h"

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

}  // namespace

void apply_detections(const cv::Mat& bgr, const std::vector<detect::Detection>& detections,
                      const std::vector<std::string>& reference_class_names,
                      MeasureReport& report) {
  if (!report.sheet) return;
  const PlaneHomography& sheet_from_image = report.sheet->sheet_from_image;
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
    // Beside the sheet, on its plane: segmented in the box, as a user's box is. Boxes that reach
    // past the plane's horizon (a person standing, the wall) are not on it.
    if (!box_on_plane_problem(d.box_in_image, sheet_from_image,
                              reference_centre_in_image(*report.sheet))
             .empty())
      continue;
    auto measured = measure_object_in_box(bgr, d.box_in_image, *report.sheet);
    auto* object = std::get_if<ObjectMeasurement>(&measured);
    if (!object) continue;
    ObjectMeasurement o = std::move(*object);
    o.label = d.class_name;
    o.score = d.score;
    o.source = ObjectSource::kDetector;
    o.bbox_in_image = d.box_in_image;
    o.overhangs_sheet = true;  // off the paper, on the plane it lies on
    report.objects.push_back(std::move(o));
  }
  for (size_t i = 0; i < report.objects.size(); ++i) report.objects[i].id = int(i) + 1;
}

}  // namespace camruler::measure
