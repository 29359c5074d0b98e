// YOLOv8 / YOLO11 detection from an Ultralytics ONNX export (`yolo export format=onnx`, any
// opset), on any OpenCV >= 4.6, at any input size that is a multiple of 32.
//
//   camruler::detect::YoloOptions options;
//   options.model_path = "yolov8n.onnx";
//   options.class_conf = {{"A4_Sheet", 0.60f}};   // the paper's reference gate
//   std::string error;
//   auto detector = camruler::detect::YoloDetector::create(options, &error);
//   if (!detector) { /* error says why, in one sentence */ }
//   std::vector<Detection> found = detector->detect(bgr);   // boxes in original pixels
//
// How a model is loaded: the ONNX graph is parsed and rewritten in memory before OpenCV sees it.
// The graph is cut at the detect head's three per-scale outputs ([N, 4*reg_max + nc, H/s, W/s]
// for s = 8, 16, 32; found by structure, not by name), everything after them (the DFL, anchor
// grid, strides, sigmoid: the parts OpenCV 4.6 cannot run) is dropped, the input is set to the
// requested size, and the decode is done here in C++ exactly as Ultralytics does it. Models
// whose head cannot be found but whose output is already decoded ([N, 4 + nc, A]: cx, cy, w, h in
// input pixels, then nc class scores) are run whole at their own input size (route kWholeGraph).
//
// Results match Ultralytics' `predict` on the same export: centered letterbox with pad 114,
// RGB, 1/255; candidates with best class score > threshold; class-aware greedy NMS; at most
// max_detections boxes, sorted by score.
//
// A detector is not thread-safe (it owns one cv::dnn::Net): use one per thread.
#pragma once

#include "camruler/detect/detector.h"

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace camruler::detect {

struct YoloOptions {
  std::string model_path;            // ONNX file; ignored when model_bytes is not empty
  std::vector<uint8_t> model_bytes;  // the ONNX file's contents, as an alternative to a path
  int input_size = 0;  // network input width in px, multiple of 32; 0 = the model's own
  // Network input height, multiple of 32; 0 = input_size (square). A rectangle matching the
  // frames' aspect is what Ultralytics' own predictor runs on video (minimal letterbox, e.g.
  // 480x384 for 640x480 frames at imgsz 480): the same detections with a fifth less work.
  // See rect_input_size() in letterbox.h. Only the head-cut route can run it.
  int input_height = 0;
  float conf_threshold = 0.25f;  // keep boxes whose best class score is above this
  float iou_threshold = 0.7f;    // NMS: suppress same-class boxes overlapping more than this
  // Per-class confidence gate, by class name: replaces conf_threshold for that class (the paper
  // gates the reference sheet at 0.60). Names the model does not have are ignored.
  std::map<std::string, float> class_conf;
  bool agnostic_nms = false;  // true: NMS across classes
  int max_detections = 300;   // per image, after NMS
  int threads = 0;    // OpenCV worker threads (process-wide: cv::setNumThreads); 0 = leave as is
  int max_batch = 1;  // images per forward pass in detect_batch (1 measured fastest on 2 cores)
};

// How a model was made runnable.
enum class YoloRoute {
  kHeadCut,     // cut at the per-scale head outputs, decode in C++ (any input size)
  kWholeGraph,  // already-decoded [N, 4 + nc, A] output run whole, at the model's own size
};

// What the ONNX file says about itself (Ultralytics metadata_props) and what the loader found.
struct YoloModelInfo {
  std::string task;                // metadata "task" ("detect"; empty when absent)
  std::string description;         // metadata "description"
  std::string version;             // metadata "version" (Ultralytics version)
  std::string author;              // metadata "author"
  std::vector<std::string> names;  // class names by id
  int model_input_width = 0;       // the export's own input size (metadata imgsz, else graph)
  int model_input_height = 0;
  int max_stride = 32;   // metadata "stride"
  int64_t opset = 0;     // default-domain opset of the file
  std::string producer;  // e.g. "pytorch 2.3.0"
  YoloRoute route = YoloRoute::kHeadCut;
  int reg_max = 16;                       // DFL bins per box side (route kHeadCut)
  std::vector<std::string> head_outputs;  // tensors the graph was cut at (route kHeadCut)
  int input_size = 0;                     // the network input width actually used
  int input_height = 0;                   // and its height
  std::size_t nodes_kept = 0;             // graph nodes handed to OpenCV
  std::size_t nodes_total = 0;            // graph nodes in the file
};

std::string to_string(YoloRoute route);

// Wall time of the last detect / detect_batch call, by stage (for benchmarks and --timings).
struct YoloTimings {
  double preprocess_ms = 0;   // letterbox, RGB, 1/255, NCHW blob
  double forward_ms = 0;      // OpenCV DNN forward pass(es)
  double postprocess_ms = 0;  // decode, NMS, map back to image pixels
  int images = 0;
};

class YoloDetector final : public Detector {
 public:
  // A ready detector, or nullptr with *error set to one sentence saying what is wrong (missing or
  // unreadable file, not ONNX, not a detect model, unknown architecture, bad option).
  static std::unique_ptr<YoloDetector> create(const YoloOptions& options, std::string* error);

  // Reads and analyses a model without making a network (for `camruler model info`).
  static std::optional<YoloModelInfo> inspect(const YoloOptions& options, std::string* error);

  // The rewritten ONNX graph exactly as handed to OpenCV (for baselines and debugging).
  static std::optional<std::vector<uint8_t>> rewritten_model(const YoloOptions& options,
                                                             std::string* error);

  ~YoloDetector() override;
  YoloDetector(const YoloDetector&) = delete;
  YoloDetector& operator=(const YoloDetector&) = delete;

  std::vector<Detection> detect(const cv::Mat& bgr) override;
  std::vector<std::vector<Detection>> detect_batch(const std::vector<cv::Mat>& images) override;
  const std::vector<std::string>& class_names() const override;

  const YoloModelInfo& info() const;
  const YoloOptions& options() const;  // model_bytes is cleared after loading
  int input_size() const;              // network input width in px
  int input_height() const;            // network input height in px
  const YoloTimings& last_timings() const;

 private:
  struct Impl;
  explicit YoloDetector(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace camruler::detect
