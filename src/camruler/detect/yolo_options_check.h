// What the YOLO detector and segmenter share before a graph exists: checking YoloOptions,
// reading the model's bytes, and the per-class confidence gates. Internal to the detect layer.
#pragma once

#include "camruler/detect/yolo_detector.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace camruler::detect {

// One sentence naming the first option out of range, or empty when all are fine.
std::string yolo_options_problem(const YoloOptions& options);

// The model's bytes (from options.model_bytes, else the file), or nullopt with *error set.
std::optional<std::vector<uint8_t>> read_yolo_model(const YoloOptions& options, std::string* error);

// conf_threshold for every class, replaced by options.class_conf for the classes named there.
std::vector<float> class_thresholds_for(const YoloOptions& options,
                                        const std::vector<std::string>& names, int num_classes);

}  // namespace camruler::detect
