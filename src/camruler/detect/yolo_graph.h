// Reading an Ultralytics YOLO ONNX export and rewriting its graph so that OpenCV >= 4.6 can run
// it at any input size (see yolo_detector.h for the routes). No OpenCV and no protobuf types in
// this interface: bytes in, bytes and a plain description out.
#pragma once

#include "camruler/detect/yolo_detector.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace camruler::detect {

struct PreparedYoloGraph {
  YoloModelInfo info;   // metadata, route, and the input size chosen
  int input_width = 0;  // network input, px
  int input_height = 0;
  int num_classes = 0;
  std::vector<uint8_t> onnx;  // the rewritten model, ready for cv::dnn::readNetFromONNX
  // Segment models only (prepare_yolo_segment_graph): the graph is also cut at the per-scale
  // mask-coefficient convolutions (Ultralytics Segment.cv4[i], [N, nm, H/s, W/s], finest first)
  // and at the prototypes (Segment.proto, output1, [N, nm, H/4, W/4]).
  int num_masks = 0;  // nm, mask coefficients per anchor
  std::vector<std::string> mask_coeff_outputs;
  std::string proto_output;
};

// Parses the model (bytes of an .onnx file), checks that it is a YOLOv8/YOLO11 detect export and
// rewrites it for the requested input width and height (0: the model's own size; height 0: the
// width, square). On failure returns nullopt with *error set to one sentence.
std::optional<PreparedYoloGraph> prepare_yolo_graph(const std::vector<uint8_t>& model,
                                                    int input_width, int input_height,
                                                    std::string* error);

// The same for a YOLOv8/YOLO11 segment export (task=segment; output0 [N, 4 + nc + nm, anchors],
// output1 the prototypes): the detect head is cut as above, plus the mask-coefficient and
// prototype tensors. Detect models are refused here, segment models by prepare_yolo_graph.
std::optional<PreparedYoloGraph> prepare_yolo_segment_graph(const std::vector<uint8_t>& model,
                                                            int input_width, int input_height,
                                                            std::string* error);

// Ultralytics writes metadata_props "names" as a Python dict literal: {0: 'person', 1: "it's"}.
// The names by id (ids must be 0..n-1), or nullopt when the text is not such a literal.
std::optional<std::vector<std::string>> parse_names_literal(const std::string& text);

}  // namespace camruler::detect
