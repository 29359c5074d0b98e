#include "camruler/io/synth_gt_json.h"

#include <stdexcept>

namespace camruler::io {
namespace {

using nlohmann::json;

// Generous bounds on what one scene may hold, so a damaged file cannot make us allocate without
// limit (a silhouette of a rendered disc has a few hundred vertices).
constexpr size_t kMaxObjects = 1000;
constexpr size_t kMaxSilhouetteVertices = 100000;

cv::Point2d to_point(const json& p) {
  return {p.at(0).get<double>(), p.at(1).get<double>()};
}

eval::TrueObject object_from(const json& o) {
  eval::TrueObject t;
  t.shape = o.value("shape", std::string("object"));
  const json& silhouette = o.at("silhouette_px");
  if (silhouette.size() > kMaxSilhouetteVertices)
    throw std::runtime_error("an object's silhouette_px has too many vertices");
  for (const json& p : silhouette) t.silhouette_px.push_back(to_point(p));
  t.length_mm = o.at("measurable").at("length_mm").get<double>();
  t.width_mm = o.at("measurable").at("width_mm").get<double>();
  t.height_mm = o.at("dims_mm").at("height").get<double>();
  t.truncated = o.value("truncated", false);
  t.visible_fraction = o.value("visible_fraction_unoccluded", 1.0);
  return t;
}

}  // namespace

std::optional<eval::TrueScene> true_scene_from_synth_gt(const json& j, std::string* error) {
  try {
    if (!j.is_object()) throw std::runtime_error("the document is not a JSON object");
    if (j.value("schema", std::string()) != kSynthGtSchema)
      throw std::runtime_error(std::string("\"schema\" is not \"") + kSynthGtSchema + "\"");
    eval::TrueScene scene;
    scene.name = j.at("image").get<std::string>();
    const json& corners = j.at("sheet").at("corners_px");
    if (corners.size() != 4) throw std::runtime_error("sheet.corners_px does not hold 4 corners");
    for (int i = 0; i < 4; ++i) scene.sheet_corners_px[i] = to_point(corners.at(i));
    const json& objects = j.at("objects");
    if (objects.size() > kMaxObjects) throw std::runtime_error("too many objects");
    for (const json& o : objects) scene.objects.push_back(object_from(o));
    if (j.contains("table")) scene.texture = j["table"].value("texture", scene.texture);
    if (j.contains("photometric"))
      scene.lighting = j["photometric"].value("condition", scene.lighting);
    if (j.contains("camera")) scene.tilt_deg = j["camera"].value("tilt_deg", 0.0);
    return scene;
  } catch (const std::exception& e) {
    if (error) *error = std::string("synth-gt/1 ground truth: ") + e.what();
    return std::nullopt;
  }
}

}  // namespace camruler::io
