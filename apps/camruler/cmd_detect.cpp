// `camruler detect IMAGE... --model FILE`: runs a YOLOv8/YOLO11 detect export on photos and prints
// (or writes as JSON, or draws) the detections in original image pixels.
#include "command.h"
#include "exit_codes.h"

#include "camruler/detect/class_gate.h"
#include "camruler/detect/detection_drawing.h"
#include "camruler/detect/yolo_detector.h"
#include "camruler/io/detection_json.h"
#include "camruler/io/image_loader.h"
#include "camruler/media/image_encoding.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>

namespace camruler::app {
namespace {

struct DetectArgs {
  std::vector<std::string> images;
  std::string model;
  int imgsz = 0;
  float conf = 0.25f;
  float iou = 0.7f;
  std::vector<std::string> class_conf;  // NAME=VALUE
  bool agnostic = false;
  int max_det = 300;
  int threads = 0;
  int batch = 1;
  std::string json;      // file, or "-" for stdout
  std::string annotate;  // folder for annotated copies
  bool timings = false;
};

int run_detect(const DetectArgs& a) {
  detect::YoloOptions options;
  options.model_path = a.model;
  options.input_size = a.imgsz;
  options.conf_threshold = a.conf;
  options.iou_threshold = a.iou;
  options.agnostic_nms = a.agnostic;
  options.max_detections = a.max_det;
  options.threads = a.threads;
  options.max_batch = a.batch;
  for (const std::string& text : a.class_conf) {
    const auto gate = detect::parse_class_gate(text);
    if (!gate) {
      std::cerr << "camruler detect: --class-conf takes NAME=VALUE (e.g. A4_Sheet=0.6), not '"
                << text << "'.\n";
      return kExitUsage;
    }
    options.class_conf[gate->first] = gate->second;
  }
  std::string error;
  auto detector = detect::YoloDetector::create(options, &error);
  if (!detector) {
    std::cerr << "camruler detect: " << error << ".\n";
    // Option values the model cannot take (thresholds, an input size) are usage errors.
    const bool usage = error.find("must be") != std::string::npos ||
                       error.find("input size") != std::string::npos ||
                       error.find("cannot run at") != std::string::npos;
    return usage ? kExitUsage : kExitModel;
  }
  if (!a.annotate.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(a.annotate, ec);
    if (ec) {
      std::cerr << "camruler detect: cannot create the folder '" << a.annotate << "'.\n";
      return kExitOutput;
    }
  }
  nlohmann::json report = {{"model", a.model},
                           {"input", detector->input_size()},
                           {"conf", a.conf},
                           {"iou", a.iou},
                           {"images", nlohmann::json::array()}};
  int failed = 0;
  const bool json_stdout = a.json == "-";
  auto report_image = [&](const std::string& path, const cv::Mat& bgr,
                          const std::vector<detect::Detection>& found) -> int {
    nlohmann::json entry = io::detected_image_to_json(path, bgr.size(), found);
    if (!json_stdout) {
      std::cout << path << ": " << found.size() << " detection" << (found.size() == 1 ? "" : "s")
                << "\n";
      for (const auto& d : found) {
        const cv::Rect2d& b = d.box_in_image;
        std::cout << std::fixed << std::setprecision(1) << "  " << std::left << std::setw(14)
                  << d.class_name << std::setprecision(3) << d.score << std::setprecision(1)
                  << "  x1 " << b.x << "  y1 " << b.y << "  x2 " << b.x + b.width << "  y2 "
                  << b.y + b.height << "\n";
      }
    }
    if (!a.annotate.empty()) {
      const auto out = std::filesystem::path(a.annotate) /
                       (std::filesystem::path(path).stem().string() + ".detect.jpg");
      if (!media::write_image(out.string(), detect::draw_detections(bgr, found))) {
        std::cerr << "camruler detect: cannot write '" << out.string() << "'.\n";
        return kExitOutput;
      }
    }
    report["images"].push_back(std::move(entry));
    return 0;
  };
  // Images are read --batch at a time so that a batch shares one forward pass.
  std::vector<std::pair<std::string, cv::Mat>> pending;
  detect::YoloTimings spent;
  auto flush = [&]() -> int {
    std::vector<cv::Mat> images;
    for (const auto& p : pending) images.push_back(p.second);
    const auto results = detector->detect_batch(images);
    const auto& t = detector->last_timings();
    spent.preprocess_ms += t.preprocess_ms;
    spent.forward_ms += t.forward_ms;
    spent.postprocess_ms += t.postprocess_ms;
    spent.images += t.images;
    for (std::size_t k = 0; k < pending.size(); ++k) {
      if (int code = report_image(pending[k].first, pending[k].second, results[k])) return code;
    }
    pending.clear();
    return 0;
  };
  for (const std::string& path : a.images) {
    auto loaded = io::load_image(path);
    if (auto* e = std::get_if<io::LoadError>(&loaded)) {
      std::cerr << "camruler detect: " << e->message << "\n";
      ++failed;
      continue;
    }
    pending.emplace_back(path, std::get<cv::Mat>(std::move(loaded)));
    if (int(pending.size()) >= std::max(1, a.batch)) {
      if (int code = flush()) return code;
    }
  }
  if (int code = flush()) return code;
  if (a.timings && spent.images > 0) {
    const double n = spent.images;
    std::cerr << std::fixed << std::setprecision(1) << "timings per image (input "
              << detector->input_size() << "): preprocess " << spent.preprocess_ms / n
              << " ms, forward " << spent.forward_ms / n << " ms, postprocess "
              << spent.postprocess_ms / n << " ms\n";
  }
  if (json_stdout) {
    std::cout << report.dump(1) << "\n";
  } else if (!a.json.empty()) {
    std::ofstream out(a.json);
    out << report.dump(1) << "\n";
    if (!out) {
      std::cerr << "camruler detect: cannot write '" << a.json << "'.\n";
      return kExitOutput;
    }
  }
  if (failed == int(a.images.size())) return kExitInput;
  return failed ? kExitPartial : kExitOk;
}

RunFn setup_detect(CLI::App& sub) {
  auto a = std::make_shared<DetectArgs>();
  sub.add_option("images", a->images, "Photos to run the detector on")->required();
  sub.add_option("--model", a->model, "YOLOv8/YOLO11 detect export (.onnx)")->required();
  sub.add_option("--imgsz", a->imgsz,
                 "Network input side in px, a multiple of 32 (default: the model's own)");
  sub.add_option("--conf", a->conf, "Confidence threshold (default 0.25)");
  sub.add_option("--iou", a->iou, "NMS IoU threshold (default 0.7)");
  sub.add_option("--class-conf", a->class_conf,
                 "Per-class confidence gate NAME=VALUE, replacing --conf for that class");
  sub.add_flag("--agnostic", a->agnostic, "Class-agnostic NMS");
  sub.add_option("--max-det", a->max_det, "At most this many detections per image (300)");
  sub.add_option("--threads", a->threads, "OpenCV worker threads (default: all cores)");
  sub.add_option("--batch", a->batch, "Images per forward pass (default 1)");
  sub.add_option("--json", a->json, "Write the detections as JSON to this file ('-': stdout)");
  sub.add_option("--annotate", a->annotate, "Write a copy of each image with boxes to this folder");
  sub.add_flag("--timings", a->timings, "Print the time per stage and image on stderr");
  return [a] { return run_detect(*a); };
}

const bool registered = register_command(
    {"detect", "Detect objects in photos with a YOLOv8/YOLO11 ONNX model", &setup_detect});

}  // namespace
}  // namespace camruler::app
