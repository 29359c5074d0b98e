#include "stereo_render_eval.h"

#include "exit_codes.h"
#include "stereo_common.h"

#include "camruler/eval/stereo_render_score.h"
#include "camruler/stereo/box_occlusion.h"
#include "camruler/stereo/distance_model.h"
#include "camruler/stereo/object_extent.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

namespace camruler::app {
namespace {

namespace fs = std::filesystem;

// A truth file larger than this is not a scene description (the renderer's are under 1 MB).
constexpr std::uintmax_t kMaxTruthBytes = 64u << 20;

struct RenderScene {
  std::string name;
  fs::path left, right;
  double focal_px = 0, baseline_mm = 0;
  cv::Point2d principal_px;
  std::vector<eval::RenderObjectTruth> objects;
};

// synth-gt boxes are [x_min, y_min, x_max, y_max] with pixel i's centre at x = i; the matcher's
// boxes have pixel i covering [i, i + 1).
cv::Rect2d corner_box(const nlohmann::json& bbox) {
  const double x0 = bbox.at(0).get<double>(), y0 = bbox.at(1).get<double>();
  const double x1 = bbox.at(2).get<double>(), y1 = bbox.at(3).get<double>();
  return {x0 + 0.5, y0 + 0.5, std::max(0.0, x1 - x0), std::max(0.0, y1 - y0)};
}

// The world-to-camera rotation of camera_left (R), row by row.
cv::Matx33d rotation_of(const nlohmann::json& r) {
  cv::Matx33d m;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) m(i, k) = r.at(i).at(k).get<double>();
  return m;
}

eval::RenderObjectTruth read_object(const nlohmann::json& o, const cv::Matx33d& camera_from_world) {
  eval::RenderObjectTruth r;
  r.id = o.value("id", -1);
  r.label = o.value("label", std::string("object"));
  r.shape = o.value("shape", std::string());
  r.box = corner_box(o.at("left").at("bbox_px"));
  const nlohmann::json& face = o.at("front_face");
  r.z_mm = face.at("Z_left_mm").get<double>();
  r.width_mm = face.at("width_mm").get<double>();
  r.height_mm = face.at("height_mm").get<double>();
  r.size_scored = eval::render_size_scored(r.shape, face.value("cos_angle_to_left_camera", 0.0));
  if (o.contains("dims_mm") && o.contains("pose")) {  // the whole object's, for its 3D box
    const nlohmann::json& dims = o.at("dims_mm");
    r.box_truth.length_mm = dims.at("length").get<double>();
    r.box_truth.width_mm = dims.at("width").get<double>();
    r.box_truth.height_mm = dims.at("height").get<double>();
    const double yaw = o.at("pose").value("yaw_deg", 0.0) * CV_PI / 180;
    r.box_truth.length_axis = camera_from_world * cv::Vec3d(std::cos(yaw), std::sin(yaw), 0);
  }
  return r;
}

// The scene of one truth file, or why it cannot be evaluated.
std::optional<RenderScene> read_scene(const fs::path& json_path, std::string* why) {
  std::error_code ec;
  if (fs::file_size(json_path, ec) > kMaxTruthBytes || ec) {
    *why = "too large or unreadable";
    return std::nullopt;
  }
  std::ifstream in(json_path);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    *why = "not JSON";
    return std::nullopt;
  }
  if (j.value("schema", "") != "synth-gt/1" || j.value("mode", "") != "stereo") {
    *why = "not a synth-gt/1 stereo scene";
    return std::nullopt;
  }
  try {
    const nlohmann::json& rig = j.at("rig");
    if (!rig.value("rectified", false)) {
      *why = "the rig is not rectified (only rectified rigs are read)";
      return std::nullopt;
    }
    RenderScene s;
    s.name = json_path.stem().string();
    s.left = json_path.parent_path() / j.at("image").get<std::string>();
    s.right = json_path.parent_path() / j.at("image_right").get<std::string>();
    s.focal_px = rig.at("K").at(0).at(0).get<double>();
    s.baseline_mm = rig.at("baseline_mm").get<double>();
    s.principal_px = {rig.at("K").at(0).at(2).get<double>(), rig.at("K").at(1).at(2).get<double>()};
    const cv::Matx33d camera_from_world =
        j.contains("camera_left") ? rotation_of(j.at("camera_left").at("R")) : cv::Matx33d::eye();
    for (const nlohmann::json& o : j.at("objects"))
      s.objects.push_back(read_object(o, camera_from_world));
    return s;
  } catch (const nlohmann::json::exception& e) {
    *why = std::string("a field is missing or of the wrong type (") + e.what() + ")";
    return std::nullopt;
  }
}

}  // namespace

int eval_stereo_renders(const std::string& dir, const stereo::MatchOptions& match,
                        bool per_object) {
  std::vector<fs::path> truth_files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".json" && e.path().filename() != "index.json")
      truth_files.push_back(e.path());
  std::sort(truth_files.begin(), truth_files.end());
  std::vector<eval::RenderObjectScore> rows;
  int scenes = 0;
  for (const fs::path& path : truth_files) {
    std::string why;
    const std::optional<RenderScene> scene = read_scene(path, &why);
    if (!scene) {
      std::cerr << "camruler eval stereo: " << path.filename().string() << ": " << why
                << ", skipped\n";
      continue;
    }
    const auto lg = load_gray(scene->left.string()), rg = load_gray(scene->right.string());
    if (!lg || !rg) {
      std::cerr << "camruler eval stereo: " << scene->name << ": images unreadable, skipped\n";
      continue;
    }
    ++scenes;
    std::vector<cv::Rect2d> boxes;
    for (const eval::RenderObjectTruth& o : scene->objects) boxes.push_back(o.box);
    const auto model = stereo::DistanceModel::pinhole(scene->focal_px, scene->baseline_mm);
    const auto matches = stereo::match_boxes_in_right(*lg, *rg, boxes, match);
    const auto extents =
        stereo::measure_object_extents(*lg, *rg, boxes, matches, model, scene->principal_px);
    for (auto& row : eval::score_render_scene(scene->name, scene->objects, matches, model, extents))
      rows.push_back(std::move(row));
  }
  if (scenes == 0) {
    std::cerr << "camruler eval stereo: no readable synth-gt/1 stereo scenes in " << dir << "\n";
    return kExitInput;
  }
  std::cout << "Renders (" << dir << "): " << scenes << " pairs, " << rows.size()
            << " objects, their true left boxes, NCC method "
            << stereo::match_method_name(match.method) << ", pinhole with the rig's f and B\n";
  if (per_object) std::cout << eval::render_per_object_text(rows);
  std::cout << eval::render_summary_text(rows);
  return kExitOk;
}

}  // namespace camruler::app
