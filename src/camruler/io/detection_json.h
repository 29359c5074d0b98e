// Detections as `camruler detect --json` writes them: class, class_id, score (3 decimals) and the
// box as [x1, y1, x2, y2] in original image pixels (1 decimal), and one entry per image; and the
// accuracy figures of `camruler eval detect --json`.
#pragma once

#include "camruler/detect/detection_metrics.h"
#include "camruler/detect/detector.h"

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace camruler::io {

nlohmann::json detection_to_json(const detect::Detection& detection);

// {"image": path, "image_size_wh": [w, h], "detections": [...]}.
nlohmann::json detected_image_to_json(const std::string& path, cv::Size image_size,
                                      const std::vector<detect::Detection>& detections);

// {"precision", "recall", "f1", "map50", "map50_95", "labels", "best_confidence", "per_class":
// [{"class", "labels", "predictions", "precision", ...}]}; classes named from `class_names` by id
// (the id itself where the model names none).
nlohmann::json detection_metrics_to_json(const detect::DetectionMetrics& metrics,
                                         const std::vector<std::string>& class_names);

}  // namespace camruler::io
