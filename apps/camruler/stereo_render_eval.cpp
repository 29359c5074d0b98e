#include "stereo_render_eval.h"

#include "exit_codes.h"
#include "stereo_common.h"

#include "camruler/io/image_loader.h"
#include "camruler/stereo/box_occlusion.h"
#include "camruler/stereo/distance_model.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

namespace camruler::app {
namespace {

namespace fs = std::filesystem;

// A box turned further than this shows one of its side faces beside the front one.
constexpr double kFaceOnDegrees = 15;
// A truth file larger than this is not a scene description (the renderer's are under 1 MB).
constexpr std::uintmax_t kMaxTruthBytes = 64u << 20;

struct RenderObject {
  int id = -1;
  std::string label, shape;
  cv::Rect2d box;  // left image, pixel-corner convention
  double truth_z_mm = 0, truth_width_mm = 0, truth_height_mm = 0;
  bool size_scored = false;  // the box shows the front face alone
};

struct RenderScene {
  std::string name;
  fs::path left, right;
  double focal_px = 0, baseline_mm = 0;
  std::vector<RenderObject> objects;
};

// synth-gt boxes are [x_min, y_min, x_max, y_max] with pixel i's centre at x = i; the matcher's
// boxes have pixel i covering [i, i + 1).
cv::Rect2d corner_box(const nlohmann::json& bbox) {
  const double x0 = bbox.at(0).get<double>(), y0 = bbox.at(1).get<double>();
  const double x1 = bbox.at(2).get<double>(), y1 = bbox.at(3).get<double>();
  return {x0 + 0.5, y0 + 0.5, std::max(0.0, x1 - x0), std::max(0.0, y1 - y0)};
}

RenderObject read_object(const nlohmann::json& o) {
  RenderObject r;
  r.id = o.value("id", -1);
  r.label = o.value("label", std::string("object"));
  r.shape = o.value("shape", std::string());
  r.box = corner_box(o.at("left").at("bbox_px"));
  const nlohmann::json& face = o.at("front_face");
  r.truth_z_mm = face.at("Z_left_mm").get<double>();
  r.truth_width_mm = face.at("width_mm").get<double>();
  r.truth_height_mm = face.at("height_mm").get<double>();
  const double cos_angle = face.value("cos_angle_to_left_camera", 0.0);
  const bool cylinder = r.shape.rfind("cylinder", 0) == 0;
  r.size_scored = cylinder || cos_angle >= std::cos(kFaceOnDegrees * CV_PI / 180);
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
    for (const nlohmann::json& o : j.at("objects")) s.objects.push_back(read_object(o));
    return s;
  } catch (const nlohmann::json::exception& e) {
    *why = std::string("a field is missing or of the wrong type (") + e.what() + ")";
    return std::nullopt;
  }
}

struct RenderRow {
  std::string scene;
  RenderObject truth;
  stereo::StereoMatch match;
  std::optional<stereo::SizeEstimate> estimate;
  std::string reason;  // why there is no estimate
};

double mean_of(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? std::nan("") : s / double(v.size());
}

void print_row(const RenderRow& r) {
  char line[200];
  std::snprintf(line, sizeof line, "%-6s %-3d %-7s %-18s %7.0f %5.0f %5.0f %s ", r.scene.c_str(),
                r.truth.id, r.truth.label.c_str(), r.truth.shape.c_str(), r.truth.truth_z_mm,
                r.truth.truth_width_mm, r.truth.truth_height_mm, r.truth.size_scored ? "*" : " ");
  std::cout << line;
  if (!r.estimate) {
    std::cout << "no result: " << r.reason << "\n";
    return;
  }
  const stereo::SizeEstimate& e = *r.estimate;
  std::snprintf(line, sizeof line, "%7.0f %5.0f %5.0f %8.2f %3d %5.1f %5.1f %5.1f", e.distance_mm,
                e.width_mm, e.height_mm, r.match.disparity_px, r.match.patches_used,
                stereo::accuracy_percent(e.distance_mm, r.truth.truth_z_mm),
                stereo::accuracy_percent(e.width_mm, r.truth.truth_width_mm),
                stereo::accuracy_percent(e.height_mm, r.truth.truth_height_mm));
  std::cout << line << (r.match.matched_by == "patches" ? "" : "  by " + r.match.matched_by)
            << "\n";
}

void print_summary(const std::vector<RenderRow>& rows) {
  std::vector<double> distance, width, height;
  int without = 0, sized = 0;
  for (const RenderRow& r : rows) {
    sized += r.truth.size_scored;
    if (!r.estimate) {
      ++without;
      continue;
    }
    distance.push_back(stereo::accuracy_percent(r.estimate->distance_mm, r.truth.truth_z_mm));
    if (!r.truth.size_scored) continue;
    width.push_back(stereo::accuracy_percent(r.estimate->width_mm, r.truth.truth_width_mm));
    height.push_back(stereo::accuracy_percent(r.estimate->height_mm, r.truth.truth_height_mm));
  }
  std::cout << "distance     " << distance.size() << " objects  " << fixed(mean_of(distance), 2)
            << "%   (against the front face's depth along the left camera's axis)\n";
  std::cout << "width        " << width.size() << " objects  " << fixed(mean_of(width), 2)
            << "%   (box x Z / f; cylinders and boxes within " << kFaceOnDegrees
            << " degrees of face-on: " << sized << " of " << rows.size() << ")\n";
  std::cout << "height       " << height.size() << " objects  " << fixed(mean_of(height), 2)
            << "%\n";
  std::cout << "no result    " << without << " of " << rows.size() << "\n";
}

}  // namespace

int eval_stereo_renders(const std::string& dir, const stereo::MatchOptions& match,
                        bool per_object) {
  std::vector<fs::path> truth_files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".json" && e.path().filename() != "index.json")
      truth_files.push_back(e.path());
  std::sort(truth_files.begin(), truth_files.end());
  std::vector<RenderRow> rows;
  int scenes = 0;
  for (const fs::path& path : truth_files) {
    std::string why;
    const std::optional<RenderScene> scene = read_scene(path, &why);
    if (!scene) {
      std::cerr << "camruler eval stereo: " << path.filename().string() << ": " << why
                << ", skipped\n";
      continue;
    }
    auto left = io::load_image(scene->left.string()), right = io::load_image(scene->right.string());
    if (!std::holds_alternative<cv::Mat>(left) || !std::holds_alternative<cv::Mat>(right)) {
      std::cerr << "camruler eval stereo: " << scene->name << ": images unreadable, skipped\n";
      continue;
    }
    ++scenes;
    cv::Mat lg, rg;
    cv::cvtColor(std::get<cv::Mat>(left), lg, cv::COLOR_BGR2GRAY);
    cv::cvtColor(std::get<cv::Mat>(right), rg, cv::COLOR_BGR2GRAY);
    std::vector<cv::Rect2d> boxes;
    for (const RenderObject& o : scene->objects) boxes.push_back(o.box);
    const std::vector<stereo::StereoMatch> matches =
        stereo::match_boxes_in_right(lg, rg, boxes, match);
    const stereo::DistanceModel model =
        stereo::DistanceModel::pinhole(scene->focal_px, scene->baseline_mm);
    for (size_t i = 0; i < scene->objects.size(); ++i) {
      RenderRow row{scene->name, scene->objects[i], matches[i], std::nullopt, matches[i].reason};
      if (row.match.matched) {
        row.estimate =
            model.estimate(row.match.disparity_px, row.truth.box.width, row.truth.box.height);
        if (!row.estimate) row.reason = "the model has no distance for this disparity";
      }
      rows.push_back(std::move(row));
    }
  }
  if (scenes == 0) {
    std::cerr << "camruler eval stereo: no readable synth-gt/1 stereo scenes in " << dir << "\n";
    return kExitInput;
  }
  std::cout << "Renders (" << dir << "): " << scenes << " pairs, " << rows.size()
            << " objects, their true left boxes, NCC method "
            << stereo::match_method_name(match.method) << ", pinhole with the rig's f and B\n";
  if (per_object) {
    // *: width and height scored (cylinder or face-on box).
    std::cout << "scene  id  label   shape              truth_Z  true_w true_h   "
                 "est_Z est_w est_h disparity patches dist% width% height%\n";
    for (const RenderRow& r : rows) print_row(r);
  }
  print_summary(rows);
  return kExitOk;
}

}  // namespace camruler::app
