// YOLOv8 / YOLO11 instance segmentation from an Ultralytics segment export
// (`yolo export format=onnx` of a -seg model, any opset) on any OpenCV >= 4.6, at any input size
// that is a multiple of 32.
//
//   camruler::detect::YoloOptions options;           // the detector's options, same meaning
//   options.model_path = "yolov8n-seg.onnx";
//   std::string error;
//   auto segmenter = camruler::detect::YoloSegmenter::create(options, &error);
//   if (!segmenter) { /* error says why, in one sentence */ }
//   for (const SegmentedDetection& s : segmenter->segment(bgr)) {
//     // s.detection: box in original pixels, class, score; s.mask: the instance's pixels
//   }
//
// How a model is loaded: as for YoloDetector (yolo_graph.h), the graph is cut at the detect
// head's per-scale outputs, and also at the per-scale mask-coefficient convolutions (Segment.cv4)
// and at the prototypes (output1); the decode after them (DFL, anchors, strides: the final Mul
// that OpenCV 4.6 cannot broadcast) is done in C++. Boxes, scores and NMS are the detector's
// (yolo_head.h, nms.h); each kept box's mask comes from its anchor's coefficients and the
// prototypes as prototype_masks.h describes (Ultralytics process_mask, then scale_image).
//
// A segmenter is not thread-safe (it owns one cv::dnn::Net): use one per thread.
#pragma once

#include "camruler/detect/detector.h"
#include "camruler/detect/prototype_masks.h"
#include "camruler/detect/yolo_detector.h"

#include <memory>
#include <string>
#include <vector>

namespace camruler::detect {

struct SegmentedDetection {
  Detection detection;  // box in original image pixels, class, score
  InstanceMask mask;    // the instance's pixels in the original image
};

class YoloSegmenter final : public Detector {
 public:
  // A ready segmenter, or nullptr with *error set to one sentence (missing or unreadable file,
  // not ONNX, not a segment model, unknown architecture, bad option). options.max_batch is
  // ignored (one image per forward pass).
  static std::unique_ptr<YoloSegmenter> create(const YoloOptions& options, std::string* error);

  ~YoloSegmenter() override;
  YoloSegmenter(const YoloSegmenter&) = delete;
  YoloSegmenter& operator=(const YoloSegmenter&) = delete;

  // Detections with their masks, by descending score.
  std::vector<SegmentedDetection> segment(const cv::Mat& bgr);
  // The same detections without computing masks (the Detector interface).
  std::vector<Detection> detect(const cv::Mat& bgr) override;
  const std::vector<std::string>& class_names() const override;

  const YoloModelInfo& info() const;  // route kHeadCut; head_outputs are the detect head's
  int num_masks() const;              // mask coefficients per box (32 for Ultralytics models)
  int input_size() const;             // network input width in px
  int input_height() const;           // network input height in px
  const YoloTimings& last_timings() const;

 private:
  struct Impl;
  explicit YoloSegmenter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace camruler::detect
