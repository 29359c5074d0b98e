// Decoding of a YOLOv8 / YOLO11 detect head in C++ (what Ultralytics' Detect module does after
// its per-scale convolutions: DFL softmax, anchor grid, strides, class sigmoid).
//
// Layout of one level of one image, [4 * reg_max + nc, H, W] row-major (NCHW without N):
//   channel k * reg_max + i, k in (left, top, right, bottom), i in [0, reg_max): DFL logits of
//     the distance from the anchor to that box side, in units of the level's stride;
//   channel 4 * reg_max + c: logit of class c.
// The anchor of cell (x, y) is ((x + 0.5) * stride, (y + 0.5) * stride) in input pixels; a side's
// distance is stride * sum_i i * softmax(logits)_i (reg_max 1: stride * the value itself).
#pragma once

#include "camruler/detect/nms.h"

#include <vector>

namespace camruler::detect {

struct HeadLevel {
  const float* data = nullptr;  // [4 * reg_max + nc, height, width], this image only
  int height = 0;
  int width = 0;
  int stride = 0;  // input pixels per cell
};

// Candidates whose best class score (sigmoid of the logit) is above class_thresholds[class];
// boxes in input pixels. class_thresholds has one entry per class.
std::vector<Candidate> decode_head(const std::vector<HeadLevel>& levels, int num_classes,
                                   int reg_max, const std::vector<float>& class_thresholds);

// Candidates from an already-decoded output [4 + nc, A] (cx, cy, w, h in input pixels, then nc
// class scores in [0, 1]), the layout of an Ultralytics export's output0 without its batch axis.
std::vector<Candidate> decode_output(const float* data, int num_anchors, int num_classes,
                                     const std::vector<float>& class_thresholds);

}  // namespace camruler::detect
