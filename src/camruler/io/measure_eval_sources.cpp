#include "camruler/io/measure_eval_sources.h"

#include "camruler/eval/measure_scene_sources.h"
#include "camruler/io/image_loader.h"
#include "camruler/io/measure_photo.h"
#include "camruler/io/scene_truth_json.h"
#include "camruler/io/synth_gt_json.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>

namespace camruler::io {

std::vector<std::filesystem::path> synth_gt_truth_files(const std::string& dir) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() == ".json" && !name.empty() && std::isdigit(uint8_t(name[0])))
      files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

eval::ScoredScene score_synth_gt_scene(const std::filesystem::path& truth_file) {
  eval::ScoredScene s;
  std::ifstream in(truth_file);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  std::string error;
  auto truth = true_scene_from_synth_gt(j, &error);
  if (!truth) {
    s.skipped = truth_file.string() + " (" + error + ")";
    return s;
  }
  s.truth = *truth;
  const std::string image = (truth_file.parent_path() / s.truth.name).string();
  // What `camruler measure PHOTO` does with its defaults.
  const MeasurePhotoOptions defaults;
  const auto measured = measure_photo_file(image, defaults);
  if (const auto* e = std::get_if<LoadError>(&measured)) {
    s.skipped = image + " (" + e->message + ")";
    return s;
  }
  s.reported = eval::reported_scene_from_measure(std::get<PhotoMeasurement>(measured).report);
  s.score = eval::score_scene(s.truth, s.reported);
  return s;
}

std::vector<std::string> synth_scene_images(const std::string& dir) {
  std::vector<std::string> images;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().extension() == ".jpg" && e.path().string().find(".annotated") == std::string::npos)
      images.push_back(e.path().string());
  std::sort(images.begin(), images.end());
  return images;
}

std::optional<eval::GeneratedScene> load_synth_scene(const std::string& image_path) {
  auto loaded = load_image(image_path);
  const std::string truth_path = image_path.substr(0, image_path.size() - 4) + ".truth.json";
  std::ifstream in(truth_path);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  auto truth = j.is_discarded() ? std::nullopt : scene_truth_from_json(j);
  if (!std::holds_alternative<cv::Mat>(loaded) || !truth) return std::nullopt;
  return eval::GeneratedScene{std::get<cv::Mat>(loaded), *truth,
                              std::filesystem::path(image_path).filename().string()};
}

}  // namespace camruler::io
