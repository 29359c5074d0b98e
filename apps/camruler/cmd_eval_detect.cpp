// `camruler eval detect --model FILE --images DIR --labels DIR`: detection accuracy on a
// YOLO-format dataset, computed as Ultralytics' `yolo val` computes it (per-class precision,
// recall, F1, mAP@0.5, mAP@0.5:0.95), and the paper's dataset check: sheet labels whose box aspect
// ratio deviates more than 15% from the sheet's.
#include "command.h"
#include "exit_codes.h"

#include "camruler/core/reference_spec.h"
#include "camruler/detect/detection_metrics.h"
#include "camruler/detect/yolo_detector.h"
#include "camruler/eval/sheet_label_check.h"
#include "camruler/io/detection_json.h"
#include "camruler/io/image_loader.h"
#include "camruler/io/yolo_dataset.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <set>
#include <sstream>

namespace camruler::app {
namespace {

namespace fs = std::filesystem;

struct EvalDetectArgs {
  std::string model;
  std::string images;
  std::string labels;
  int imgsz = 0;
  float conf = 0.001f;  // Ultralytics val's default: the full precision-recall curve
  float iou = 0.7f;
  std::string json;
  bool check_only = false;
  std::string reference = "a4";
  std::vector<std::string> sheet_classes = {"A4_Sheet", "a4", "a4_sheet", "sheet", "paper"};
  double aspect_tolerance = 0.15;
};

int run_eval_detect(const EvalDetectArgs& a) {
  const char* me = "camruler eval detect: ";
  std::error_code ec;
  if (!fs::is_directory(a.images, ec) || !fs::is_directory(a.labels, ec)) {
    std::cerr << me << "--images and --labels must be folders ('" << a.images << "', '" << a.labels
              << "').\n";
    return kExitInput;
  }
  std::string error;
  const auto spec = parse_reference_spec(a.reference, &error);
  if (!spec || spec->is_disc()) {
    std::cerr << me << "--reference must be a rectangle: " << error << "\n";
    return kExitUsage;
  }
  std::unique_ptr<detect::YoloDetector> detector;
  std::vector<std::string> names;
  if (!a.check_only) {
    if (a.model.empty()) {
      std::cerr << me << "--model is required unless --check-only is given.\n";
      return kExitUsage;
    }
    detect::YoloOptions o;
    o.model_path = a.model;
    o.input_size = a.imgsz;
    o.conf_threshold = a.conf;
    o.iou_threshold = a.iou;
    detector = detect::YoloDetector::create(o, &error);
    if (!detector) {
      std::cerr << me << error << ".\n";
      return kExitModel;
    }
    names = detector->class_names();
  }
  const auto images = io::list_dataset_images(a.images);
  if (images.empty()) {
    std::cerr << me << "no images (.jpg, .png, ...) in '" << a.images << "'.\n";
    return kExitInput;
  }
  // Sheet classes by id: from the model's names, or (check only) the dataset's data.yaml order is
  // unknown, so ids named by the model are required for the check unless --check-only, where
  // class 0 is taken as the sheet (the order `camruler dataset synth` writes: A4_Sheet, Object).
  std::set<int> sheet_ids;
  for (std::size_t c = 0; c < names.size(); ++c) {
    if (std::find(a.sheet_classes.begin(), a.sheet_classes.end(), names[c]) !=
        a.sheet_classes.end())
      sheet_ids.insert(int(c));
  }
  if (a.check_only) sheet_ids.insert(0);

  detect::DetectionEvaluator evaluator;
  eval::SheetLabelCheck sheet_check(sheet_ids, spec->aspect(), a.aspect_tolerance);
  int failed = 0;
  for (const fs::path& image_path : images) {
    auto loaded = io::load_image(image_path.string());
    if (auto* e = std::get_if<io::LoadError>(&loaded)) {
      std::cerr << me << e->message << "\n";
      ++failed;
      continue;
    }
    const cv::Mat& bgr = std::get<cv::Mat>(loaded);
    const fs::path label_path = fs::path(a.labels) / (image_path.stem().string() + ".txt");
    auto labels = io::read_yolo_labels(label_path, bgr.size());
    if (auto* problem = std::get_if<std::string>(&labels)) {
      std::cerr << me << *problem << "\n";
      ++failed;
      continue;
    }
    std::vector<detect::LabeledBox> truth;
    for (const io::YoloLabel& l : std::get<std::vector<io::YoloLabel>>(labels)) {
      truth.push_back({l.box_in_image, l.class_id});
      sheet_check.add(label_path.string(), l.line, l.class_id, l.box_in_image);
    }
    if (detector) evaluator.add(detector->detect(bgr), truth);
  }

  nlohmann::json flagged = nlohmann::json::array();
  for (const eval::FlaggedSheetLabel& f : sheet_check.flagged())
    flagged.push_back({{"label", f.label_file},
                       {"line", f.line},
                       {"aspect", f.aspect},
                       {"deviation", f.deviation}});
  const int sheet_labels = sheet_check.sheet_labels();
  nlohmann::json report = {{"images", images.size() - std::size_t(failed)},
                           {"sheet_labels", sheet_labels},
                           {"sheet_aspect", spec->aspect()},
                           {"flagged_sheet_labels", flagged}};
  if (detector) {
    const detect::DetectionMetrics m = evaluator.compute();
    auto name = [&](int c) {
      return c >= 0 && c < int(names.size()) ? names[std::size_t(c)] : std::to_string(c);
    };
    std::cout << std::left << std::setw(16) << "class" << std::right << std::setw(8) << "labels"
              << std::setw(8) << "P" << std::setw(8) << "R" << std::setw(8) << "F1" << std::setw(8)
              << "mAP50" << std::setw(10) << "mAP50-95"
              << "\n";
    auto row = [](const std::string& n, int labels, double p, double r, double f1, double m50,
                  double m) {
      std::cout << std::left << std::setw(16) << n << std::right << std::setw(8) << labels
                << std::fixed << std::setprecision(3) << std::setw(8) << p << std::setw(8) << r
                << std::setw(8) << f1 << std::setw(8) << m50 << std::setw(10) << m << "\n";
    };
    row("all", m.labels, m.precision, m.recall, m.f1, m.map50, m.map50_95);
    for (const auto& c : m.per_class)
      row(name(c.class_id), c.labels, c.precision, c.recall, c.f1, c.ap50, c.ap50_95);
    report["metrics"] = io::detection_metrics_to_json(m, names);
    report["model"] = a.model;
    report["input"] = detector->input_size();
  }
  std::cout << "dataset check: " << flagged.size() << " of " << sheet_labels
            << " sheet labels deviate more than " << int(std::lround(a.aspect_tolerance * 100))
            << "% from the sheet's aspect ratio " << std::fixed << std::setprecision(3)
            << spec->aspect() << "\n";
  for (const auto& f : flagged) {
    std::cout << "  " << f["label"].get<std::string>() << ":" << f["line"].get<int>() << " aspect "
              << std::setprecision(3) << f["aspect"].get<double>() << "\n";
  }
  if (!a.json.empty()) {
    std::ofstream out(a.json);
    out << report.dump(1) << "\n";
    if (!out) {
      std::cerr << me << "cannot write '" << a.json << "'.\n";
      return kExitOutput;
    }
  }
  if (failed == int(images.size())) return kExitInput;
  return failed ? kExitPartial : kExitOk;
}

RunFn setup_eval_detect(CLI::App& sub) {
  auto a = std::make_shared<EvalDetectArgs>();
  sub.add_option("--model", a->model, "YOLOv8/YOLO11 detect export (.onnx)");
  sub.add_option("--images", a->images, "Folder of images")->required();
  sub.add_option("--labels", a->labels, "Folder of YOLO-format labels (<image stem>.txt)")
      ->required();
  sub.add_option("--imgsz", a->imgsz, "Network input side (default: the model's own)");
  sub.add_option("--conf", a->conf, "Confidence threshold (default 0.001, as Ultralytics val)");
  sub.add_option("--iou", a->iou, "NMS IoU threshold (default 0.7, as Ultralytics val)");
  sub.add_option("--json", a->json, "Write the report as JSON to this file");
  sub.add_flag("--check-only", a->check_only,
               "Only the dataset check (no model; class 0 is the sheet)");
  sub.add_option("--reference", a->reference, "The sheet for the aspect check (default a4)");
  sub.add_option("--sheet-classes", a->sheet_classes,
                 "Class names that mean the sheet (default A4_Sheet a4 a4_sheet sheet paper)");
  sub.add_option("--aspect-tolerance", a->aspect_tolerance,
                 "Flag sheet labels deviating more than this fraction (default 0.15)");
  return [a] { return run_eval_detect(*a); };
}

const bool registered = register_command(
    {"eval detect", "Detection accuracy (P, R, F1, mAP) on a YOLO-format dataset, as Ultralytics",
     &setup_eval_detect});

}  // namespace
}  // namespace camruler::app
