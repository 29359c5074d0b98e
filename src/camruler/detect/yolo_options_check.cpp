#include "camruler/detect/yolo_options_check.h"

#include <algorithm>
#include <fstream>
#include <iterator>

namespace camruler::detect {

std::string yolo_options_problem(const YoloOptions& o) {
  if (!(o.conf_threshold >= 0 && o.conf_threshold <= 1))
    return "the confidence threshold must be between 0 and 1";
  if (!(o.iou_threshold >= 0 && o.iou_threshold <= 1))
    return "the IoU threshold must be between 0 and 1";
  for (const auto& [name, t] : o.class_conf) {
    if (!(t >= 0 && t <= 1))
      return "the confidence gate of class '" + name + "' must be between 0 and 1";
  }
  if (o.input_size < 0 || o.input_size > 8192 || o.input_height < 0 || o.input_height > 8192)
    return "the input size must be 0 (the model's own) or a multiple of 32";
  if (o.max_batch < 1) return "the batch size must be at least 1";
  if (o.max_detections < 1) return "the maximum number of detections must be >= 1";
  return {};
}

std::optional<std::vector<uint8_t>> read_yolo_model(const YoloOptions& o, std::string* error) {
  auto fail = [&](const std::string& why) -> std::optional<std::vector<uint8_t>> {
    if (error) *error = why;
    return std::nullopt;
  };
  if (!o.model_bytes.empty()) return o.model_bytes;
  if (o.model_path.empty()) return fail("no model file was given");
  std::ifstream in(o.model_path, std::ios::binary);
  if (!in) return fail("the model file '" + o.model_path + "' cannot be opened");
  std::vector<uint8_t> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) return fail("the model file '" + o.model_path + "' cannot be read");
  return bytes;
}

std::vector<float> class_thresholds_for(const YoloOptions& options,
                                        const std::vector<std::string>& names, int num_classes) {
  std::vector<float> thresholds(std::size_t(std::max(0, num_classes)), options.conf_threshold);
  for (const auto& [name, t] : options.class_conf) {
    const auto it = std::find(names.begin(), names.end(), name);
    const auto id = std::size_t(it - names.begin());
    if (it != names.end() && id < thresholds.size()) thresholds[id] = t;
  }
  return thresholds;
}

}  // namespace camruler::detect
