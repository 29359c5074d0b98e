// Objects found by a detector (YOLO) in a measurement: each box is a region in which the exact
// outline is segmented, so dimensions stay as accurate as the model-free path. Boxes on the
// sheet label the model-free outlines they contain; boxes beside the sheet are segmented with
// GrabCut inside the box and measured on the sheet's plane, which extends past the paper.
#pragma once

#include "camruler/detect/detector.h"
#include "camruler/measure/measure_pipeline.h"

#include <string>
#include <vector>

namespace camruler::measure {

// `detections`: in image pixels. Reference-class boxes (names in `reference_class_names`, any
// case) are skipped. Appends to / relabels report.objects; report must hold a sheet.
void apply_detections(const cv::Mat& bgr, const std::vector<detect::Detection>& detections,
                      const std::vector<std::string>& reference_class_names, MeasureReport& report);

}  // namespace camruler::measure
