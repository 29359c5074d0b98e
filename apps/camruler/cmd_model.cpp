// `camruler model info FILE`: what an ONNX export says about itself and how camruler loads it.
// `camruler model cut FILE -o OUT`: writes the rewritten graph exactly as handed to OpenCV (for
// baselines in other languages and for debugging).
#include "command.h"
#include "exit_codes.h"

#include "camruler/detect/yolo_detector.h"

#include <nlohmann/json.hpp>
#include <opencv2/core/version.hpp>

#include <fstream>
#include <iostream>

namespace camruler::app {
namespace {

struct ModelArgs {
  std::string model;
  int imgsz = 0;
  bool json = false;
  std::string output;
};

int run_info(const ModelArgs& a) {
  detect::YoloOptions o;
  o.model_path = a.model;
  o.input_size = a.imgsz;
  std::string error;
  auto detector = detect::YoloDetector::create(o, &error);
  if (!detector) {
    std::cerr << "camruler model info: " << error << ".\n";
    return error.find("input size") != std::string::npos ? kExitUsage : kExitModel;
  }
  const detect::YoloModelInfo& i = detector->info();
  if (a.json) {
    nlohmann::json j = {
        {"model", a.model},
        {"task", i.task},
        {"description", i.description},
        {"version", i.version},
        {"author", i.author},
        {"producer", i.producer},
        {"opset", i.opset},
        {"names", i.names},
        {"imgsz", {i.model_input_height, i.model_input_width}},
        {"stride", i.max_stride},
        {"route", i.route == detect::YoloRoute::kHeadCut ? "head-cut" : "whole-graph"},
        {"reg_max", i.reg_max},
        {"head_outputs", i.head_outputs},
        {"input", i.input_size},
        {"nodes_kept", i.nodes_kept},
        {"nodes_total", i.nodes_total},
        {"opencv", CV_VERSION}};
    std::cout << j.dump(1) << "\n";
    return kExitOk;
  }
  std::cout << "model        " << a.model << "\n"
            << "task         " << (i.task.empty() ? "(not stated; detect assumed)" : i.task) << "\n"
            << "description  " << i.description << "\n"
            << "version      " << i.version << (i.author.empty() ? "" : " (" + i.author + ")")
            << "\n"
            << "producer     " << i.producer << ", opset " << i.opset << "\n"
            << "input        " << i.model_input_width << "x" << i.model_input_height
            << " (export), running at " << i.input_size << "x" << i.input_size << ", stride "
            << i.max_stride << "\n"
            << "classes      " << i.names.size() << ":";
  for (std::size_t c = 0; c < i.names.size(); ++c) std::cout << (c ? ", " : " ") << i.names[c];
  std::cout << "\nroute        " << detect::to_string(i.route) << "\n";
  if (i.route == detect::YoloRoute::kHeadCut) {
    std::cout << "head         reg_max " << i.reg_max << ", cut at";
    for (const auto& h : i.head_outputs) std::cout << " " << h;
    std::cout << "\n";
  }
  std::cout << "graph        " << i.nodes_kept << " of " << i.nodes_total
            << " nodes handed to OpenCV " << CV_VERSION << " (loads and runs)\n";
  return kExitOk;
}

int run_cut(const ModelArgs& a) {
  detect::YoloOptions o;
  o.model_path = a.model;
  o.input_size = a.imgsz;
  std::string error;
  const auto bytes = detect::YoloDetector::rewritten_model(o, &error);
  if (!bytes) {
    std::cerr << "camruler model cut: " << error << ".\n";
    return kExitModel;
  }
  std::ofstream out(a.output, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes->data()), std::streamsize(bytes->size()));
  if (!out) {
    std::cerr << "camruler model cut: cannot write '" << a.output << "'.\n";
    return kExitOutput;
  }
  return kExitOk;
}

RunFn setup_info(CLI::App& sub) {
  auto a = std::make_shared<ModelArgs>();
  sub.add_option("model", a->model, "ONNX export of a YOLOv8/YOLO11 detect model")->required();
  sub.add_option("--imgsz", a->imgsz,
                 "Input side to check, a multiple of 32 (default: the model's)");
  sub.add_flag("--json", a->json, "Print JSON");
  return [a] { return run_info(*a); };
}

RunFn setup_cut(CLI::App& sub) {
  auto a = std::make_shared<ModelArgs>();
  sub.add_option("model", a->model, "ONNX export of a YOLOv8/YOLO11 detect model")->required();
  sub.add_option("-o,--output", a->output, "Where to write the rewritten ONNX graph")->required();
  sub.add_option("--imgsz", a->imgsz, "Input side, a multiple of 32 (default: the model's)");
  return [a] { return run_cut(*a); };
}

const bool registered_info = register_command(
    {"model info", "Print a YOLO ONNX model's metadata and how camruler loads it", &setup_info});
const bool registered_cut = register_command(
    {"model cut", "Write the rewritten YOLO graph camruler hands to OpenCV", &setup_cut});

}  // namespace
}  // namespace camruler::app
