#include "camruler/io/scene_truth_json.h"

namespace camruler::io {
namespace {

using nlohmann::json;

json point(const cv::Point2d& p) {
  return json::array({p.x, p.y});
}

cv::Point2d to_point(const json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>()};
}

json metrics_json(const ShapeMetrics& m) {
  return {{"length_mm", m.length_mm},
          {"width_mm", m.width_mm},
          {"angle_deg", m.angle_deg},
          {"extent_x_mm", m.extent_x_mm},
          {"extent_y_mm", m.extent_y_mm},
          {"diagonal_mm", m.diagonal_mm},
          {"area_mm2", m.area_mm2},
          {"max_feret_mm", m.max_feret_mm},
          {"centroid_mm", point(m.centroid_mm)}};
}

ShapeMetrics metrics_from(const json& j) {
  ShapeMetrics m;
  m.length_mm = j.at("length_mm").get<double>();
  m.width_mm = j.at("width_mm").get<double>();
  m.angle_deg = j.value("angle_deg", 0.0);
  m.extent_x_mm = j.value("extent_x_mm", 0.0);
  m.extent_y_mm = j.value("extent_y_mm", 0.0);
  m.diagonal_mm = j.value("diagonal_mm", 0.0);
  m.area_mm2 = j.value("area_mm2", 0.0);
  m.max_feret_mm = j.value("max_feret_mm", 0.0);
  if (j.contains("centroid_mm")) m.centroid_mm = to_point(j.at("centroid_mm"));
  return m;
}

template <int R, int C>
json matrix(const cv::Matx<double, R, C>& m) {
  json rows = json::array();
  for (int r = 0; r < R; ++r) {
    json row = json::array();
    for (int c = 0; c < C; ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

template <int R, int C>
cv::Matx<double, R, C> to_matrix(const json& j) {
  cv::Matx<double, R, C> m;
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < C; ++c) m(r, c) = j.at(r).at(c).get<double>();
  return m;
}

}  // namespace

json scene_truth_to_json(const synth::SceneTruth& t) {
  json sheets = json::array();
  for (const auto& corners : t.sheet_corners_in_image) {
    json c = json::array();
    for (const auto& p : corners) c.push_back(point(p));
    sheets.push_back({{"corners_in_image", c}});
  }
  json objects = json::array();
  for (const auto& o : t.objects) {
    json silhouette = json::array();
    for (const auto& p : o.silhouette_in_image) silhouette.push_back(point(p));
    objects.push_back(
        {{"kind", o.kind},
         {"metrics", metrics_json(o.metrics)},
         {"height_mm", o.height_mm},
         {"center_in_image", point(o.center_in_image)},
         {"center_in_sheet", point(o.center_in_sheet)},
         {"overhangs_sheet", o.overhangs_sheet},
         {"fully_visible", o.fully_visible},
         {"bbox_in_image",
          {o.bbox_in_image.x, o.bbox_in_image.y, o.bbox_in_image.width, o.bbox_in_image.height}},
         {"silhouette_in_image", silhouette}});
  }
  json dist = json::array();
  for (int i = 0; i < 5; ++i) dist.push_back(t.distortion[i]);
  return {{"format", "camruler.scene_truth"},
          {"version", kSceneTruthFormatVersion},
          {"image_size", {t.image_size.width, t.image_size.height}},
          {"intrinsics", matrix(t.intrinsics)},
          {"distortion", dist},
          {"rotation_cam_from_world", matrix(t.cam_from_world.rotation)},
          {"translation_cam_from_world",
           {t.cam_from_world.translation[0], t.cam_from_world.translation[1],
            t.cam_from_world.translation[2]}},
          {"tilt_deg", t.tilt_deg},
          {"lighting", t.lighting},
          {"table", t.table},
          {"sheets", sheets},
          {"objects", objects}};
}

std::optional<synth::SceneTruth> scene_truth_from_json(const json& j, std::string* error) {
  try {
    if (!j.is_object()) throw std::runtime_error("the document is not a JSON object");
    if (j.value("format", std::string()) != "camruler.scene_truth")
      throw std::runtime_error("\"format\" is not \"camruler.scene_truth\"");
    synth::SceneTruth t;
    if (j.contains("image_size"))
      t.image_size = cv::Size(j["image_size"].at(0).get<int>(), j["image_size"].at(1).get<int>());
    t.intrinsics = to_matrix<3, 3>(j.at("intrinsics"));
    if (j.contains("distortion"))
      for (int i = 0; i < 5; ++i) t.distortion[i] = j["distortion"].at(i).get<double>();
    if (j.contains("rotation_cam_from_world"))
      t.cam_from_world.rotation = to_matrix<3, 3>(j["rotation_cam_from_world"]);
    if (j.contains("translation_cam_from_world"))
      for (int i = 0; i < 3; ++i)
        t.cam_from_world.translation[i] = j["translation_cam_from_world"].at(i).get<double>();
    t.tilt_deg = j.value("tilt_deg", 0.0);
    t.lighting = j.value("lighting", std::string());
    t.table = j.value("table", std::string());
    for (const auto& s : j.at("sheets")) {
      std::array<cv::Point2d, 4> corners;
      const json& c = s.at("corners_in_image");
      for (int i = 0; i < 4; ++i) corners[i] = to_point(c.at(i));
      t.sheet_corners_in_image.push_back(corners);
    }
    for (const auto& o : j.at("objects")) {
      synth::ObjectTruth ot;
      ot.kind = o.at("kind").get<std::string>();
      ot.metrics = metrics_from(o.at("metrics"));
      ot.height_mm = o.value("height_mm", 0.0);
      if (o.contains("center_in_image")) ot.center_in_image = to_point(o["center_in_image"]);
      if (o.contains("center_in_sheet")) ot.center_in_sheet = to_point(o["center_in_sheet"]);
      ot.overhangs_sheet = o.value("overhangs_sheet", false);
      ot.fully_visible = o.value("fully_visible", true);
      if (o.contains("bbox_in_image")) {
        const json& b = o["bbox_in_image"];
        ot.bbox_in_image = cv::Rect2d(b.at(0).get<double>(), b.at(1).get<double>(),
                                      b.at(2).get<double>(), b.at(3).get<double>());
      }
      if (o.contains("silhouette_in_image"))
        for (const auto& p : o["silhouette_in_image"])
          ot.silhouette_in_image.push_back(to_point(p));
      t.objects.push_back(ot);
    }
    return t;
  } catch (const std::exception& e) {
    if (error) *error = std::string("scene truth JSON: ") + e.what();
    return std::nullopt;
  }
}

}  // namespace camruler::io
