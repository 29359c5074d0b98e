// Which detector class names mean the scale reference (the sheet) rather than an object to
// measure: a two-class model trained on `camruler dataset synth` data calls it A4_Sheet; other
// datasets use other names. Matching ignores case.
#pragma once

#include "camruler/detect/detector.h"

#include <string>
#include <vector>

namespace camruler::detect {

// A4_Sheet, a4, a4_sheet, sheet, paper.
const std::vector<std::string>& default_reference_class_names();

bool is_reference_class(
    const std::string& class_name,
    const std::vector<std::string>& reference_names = default_reference_class_names());

// Detections split into the reference ones and the others, each keeping its order (by score).
struct SplitDetections {
  std::vector<Detection> references;
  std::vector<Detection> objects;
};
SplitDetections split_reference_detections(
    const std::vector<Detection>& detections,
    const std::vector<std::string>& reference_names = default_reference_class_names());

}  // namespace camruler::detect
