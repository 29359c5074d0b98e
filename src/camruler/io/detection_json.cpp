#include "camruler/io/detection_json.h"

#include <cmath>

namespace camruler::io {
namespace {

double round1(double v) {
  return std::round(v * 10) / 10;
}

}  // namespace

nlohmann::json detection_to_json(const detect::Detection& d) {
  const cv::Rect2d& b = d.box_in_image;
  return {{"class", d.class_name},
          {"class_id", d.class_id},
          {"score", std::round(d.score * 1000) / 1000},
          {"xyxy", {round1(b.x), round1(b.y), round1(b.x + b.width), round1(b.y + b.height)}}};
}

nlohmann::json detected_image_to_json(const std::string& path, cv::Size image_size,
                                      const std::vector<detect::Detection>& detections) {
  nlohmann::json entry = {{"image", path},
                          {"image_size_wh", {image_size.width, image_size.height}},
                          {"detections", nlohmann::json::array()}};
  for (const auto& d : detections) entry["detections"].push_back(detection_to_json(d));
  return entry;
}

nlohmann::json detection_metrics_to_json(const detect::DetectionMetrics& m,
                                         const std::vector<std::string>& class_names) {
  auto name = [&](int c) {
    return c >= 0 && c < int(class_names.size()) ? class_names[std::size_t(c)] : std::to_string(c);
  };
  nlohmann::json classes = nlohmann::json::array();
  for (const auto& c : m.per_class)
    classes.push_back({{"class", name(c.class_id)},
                       {"labels", c.labels},
                       {"predictions", c.predictions},
                       {"precision", c.precision},
                       {"recall", c.recall},
                       {"f1", c.f1},
                       {"map50", c.ap50},
                       {"map50_95", c.ap50_95}});
  return {{"precision", m.precision},
          {"recall", m.recall},
          {"f1", m.f1},
          {"map50", m.map50},
          {"map50_95", m.map50_95},
          {"labels", m.labels},
          {"best_confidence", m.best_confidence},
          {"per_class", classes}};
}

}  // namespace camruler::io
