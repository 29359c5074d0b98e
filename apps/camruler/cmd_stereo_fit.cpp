// `camruler stereo collect` and `camruler stereo fit`: record the reference object's disparity and
// box size at known distances (CSV), then fit the linear or mlp distance-and-size model on it.
#include "command.h"
#include "exit_codes.h"
#include "stereo_common.h"
#include "stereo_input.h"

#include "camruler/detect/yolo_detector.h"
#include "camruler/io/mot_io.h"
#include "camruler/io/stereo_calibration_io.h"
#include "camruler/io/stereo_model_io.h"
#include "camruler/stereo/board_calibration.h"
#include "camruler/stereo/distance_model.h"
#include "camruler/stereo/ncc_matcher.h"
#include "camruler/stereo/rectifier.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

namespace camruler::app {
namespace {

constexpr const char* kCsvHeader =
    "distance_mm,disparity_px,box_width_px,box_height_px,object_width_mm,object_height_mm,"
    "disparity_paper_px,match_score";

// Reads the CSV written by stereo collect (columns found by the header's names).
bool read_reference_csv(const std::string& path, std::vector<stereo::ReferenceSample>& samples,
                        std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = "cannot read " + path;
    return false;
  }
  std::string line;
  if (!std::getline(in, line)) {
    error = path + " is empty";
    return false;
  }
  std::vector<std::string> names;
  {
    std::stringstream s(line);
    std::string name;
    while (std::getline(s, name, ','))
      names.push_back(name.substr(0, name.find_last_not_of(" \r") + 1));
  }
  const char* needed[] = {"distance_mm",   "disparity_px",    "box_width_px",
                          "box_height_px", "object_width_mm", "object_height_mm"};
  std::map<std::string, size_t> col;
  for (size_t i = 0; i < names.size(); ++i) col[names[i]] = i;
  for (const char* n : needed)
    if (!col.count(n)) {
      error = path + " lacks the column " + n + " (header: " + kCsvHeader + ")";
      return false;
    }
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.find_first_not_of(" \r") == std::string::npos) continue;
    std::vector<double> v;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) {
      try {
        v.push_back(std::stod(cell));
      } catch (...) {
        error = path + ":" + std::to_string(number) + ": '" + cell + "' is not a number";
        return false;
      }
    }
    if (v.size() < names.size()) {
      error = path + ":" + std::to_string(number) + ": too few columns";
      return false;
    }
    samples.push_back({v[col["distance_mm"]], v[col["disparity_px"]], v[col["box_width_px"]],
                       v[col["box_height_px"]], v[col["object_width_mm"]],
                       v[col["object_height_mm"]]});
  }
  return true;
}

struct FitCliOptions {
  std::string data, output, type = "mlp";
  int epochs = 1000, batch = 1;
  double lr = 1e-3;
  uint64_t seed = 7;
};

RunFn setup_stereo_fit(CLI::App& sub) {
  auto o = std::make_shared<FitCliOptions>();
  sub.add_option("data", o->data, "reference CSV written by stereo collect")->required();
  sub.add_option("-o,--output", o->output, "model file to write (YAML)")->required();
  sub.add_option("--type", o->type, "mlp (the paper's network) or linear")->capture_default_str();
  sub.add_option("--epochs", o->epochs, "mlp epochs")->capture_default_str();
  sub.add_option("--lr", o->lr, "mlp Adam learning rate")->capture_default_str();
  sub.add_option("--batch", o->batch, "mlp samples per Adam step")->capture_default_str();
  sub.add_option("--seed", o->seed, "mlp initial weights")->capture_default_str();
  return [o]() -> int {
    const char* me = "camruler stereo fit: ";
    const auto kind = stereo::parse_model_kind(o->type);
    if (!kind || *kind == stereo::ModelKind::kPinhole) {
      std::cerr << me << "--type is mlp or linear (pinhole comes from the calibration).\n";
      return kExitUsage;
    }
    if (o->epochs < 1 || !(o->lr > 0) || o->batch < 1) {
      std::cerr << me << "--epochs, --lr and --batch must be positive.\n";
      return kExitUsage;
    }
    std::vector<stereo::ReferenceSample> samples;
    std::string error;
    if (!read_reference_csv(o->data, samples, error)) {
      std::cerr << me << error << "\n";
      return kExitInput;
    }
    stereo::FitOptions options;
    options.mlp.epochs = o->epochs;
    options.mlp.learning_rate = o->lr;
    options.mlp.batch_size = o->batch;
    options.seed = o->seed;
    const stereo::FitReport report = stereo::fit_model(*kind, samples, options);
    if (!report.ok) {
      std::cerr << me << report.reason << ".\n";
      return kExitInput;
    }
    std::cout << stereo::model_kind_name(*kind) << " fitted on " << samples.size()
              << " reference samples\n";
    if (*kind == stereo::ModelKind::kMlp) {
      std::cout << "training loss (MSE on standardised " << (report.model.log_space ? "log " : "")
                << "outputs): first epoch " << fixed(report.loss_per_epoch.front(), 5) << ", last "
                << fixed(report.final_loss, 6) << "\n";
    }
    std::cout << "distance_mm  distance_err_mm  width_err_mm  height_err_mm\n";
    for (const auto& r : report.residuals)
      std::cout << fixed(r.distance_mm, 1) << "       " << fixed(r.distance_error_mm, 2)
                << "          " << fixed(r.width_error_mm, 2) << "          "
                << fixed(r.height_error_mm, 2) << "\n";
    const std::string write_error = io::write_distance_model(o->output, report.model);
    if (!write_error.empty()) {
      std::cerr << me << write_error << "\n";
      return kExitOutput;
    }
    return kExitOk;
  };
}

struct CollectOptions {
  std::string left, right, sbs, calib, boxes, model, output, object = "200x150",
                                                             disparity = "subpixel";
  std::vector<double> distances;
  int imgsz = 480, id = -1, band = 3;
  double margin = 0;
};

RunFn setup_stereo_collect(CLI::App& sub) {
  auto o = std::make_shared<CollectOptions>();
  sub.add_option("--left", o->left, "left frames (video, glob, folder, camera)");
  sub.add_option("--right", o->right, "right frames");
  sub.add_option("--sbs", o->sbs, "one side-by-side stream instead");
  sub.add_option("--calib", o->calib, "rectify with this stereo calibration first");
  sub.add_option("--boxes", o->boxes, "left boxes of the reference object (MOT text)");
  sub.add_option("--model", o->model, "YOLO ONNX model to find it instead");
  sub.add_option("--imgsz", o->imgsz, "detector input size")->capture_default_str();
  sub.add_option("--id", o->id, "the reference object's id in --boxes (default: the largest box)");
  sub.add_option("--distances", o->distances,
                 "true distance in mm of each frame (or group of frames)")
      ->delimiter(',')
      ->required();
  sub.add_option("--object", o->object, "reference object width x height in mm")
      ->capture_default_str();
  sub.add_option("--band", o->band, "rows searched above and below")->capture_default_str();
  sub.add_option("--margin", o->margin, "template margin, fraction of the box")
      ->capture_default_str();
  sub.add_option("--disparity", o->disparity, "subpixel or paper")->capture_default_str();
  sub.add_option("-o,--output", o->output, "CSV to write")->required();
  return [o]() -> int {
    const char* me = "camruler stereo collect: ";
    const auto object = parse_size(o->object);
    if (!object || (o->sbs.empty() && (o->left.empty() || o->right.empty())) ||
        o->boxes.empty() == o->model.empty() || o->distances.empty()) {
      std::cerr << me
                << "give --left/--right or --sbs, one of --boxes/--model, --distances and "
                   "--object WxH.\n";
      return kExitUsage;
    }
    std::string error;
    auto source = o->sbs.empty() ? StereoSource::open_pair(o->left, o->right, error)
                                 : StereoSource::open_side_by_side(o->sbs, error);
    if (!source) {
      std::cerr << me << error << "\n";
      return kExitInput;
    }
    std::optional<stereo::StereoCalibration> calib;
    if (!o->calib.empty()) {
      auto read = io::read_stereo_calibration(o->calib);
      if (auto* e = std::get_if<std::string>(&read)) {
        std::cerr << me << *e << "\n";
        return kExitInput;
      }
      calib = std::get<stereo::StereoCalibration>(read);
    }
    std::map<int, std::vector<io::MotRecord>> boxes;
    std::unique_ptr<detect::YoloDetector> detector;
    if (!o->boxes.empty()) {
      auto read = io::read_mot_file(o->boxes);
      if (auto* e = std::get_if<io::MotReadError>(&read)) {
        std::cerr << me << e->message << "\n";
        return kExitInput;
      }
      for (const auto& r : std::get<std::vector<io::MotRecord>>(read)) boxes[r.frame].push_back(r);
    } else {
      detect::YoloOptions yo;
      yo.model_path = o->model;
      yo.input_size = o->imgsz;
      detector = detect::YoloDetector::create(yo, &error);
      if (!detector) {
        std::cerr << me << error << "\n";
        return kExitModel;
      }
    }
    struct Row {
      double disparity, paper, w, h, score;
    };
    std::vector<Row> rows;
    std::optional<stereo::Rectifier> rectifier;
    stereo::MatchOptions match;
    match.band_px = o->band;
    match.margin_fraction = o->margin;
    for (int frame = 1;; ++frame) {
      auto pair = source->next(error);
      if (!error.empty()) {
        std::cerr << me << error << "\n";
        return kExitInput;
      }
      if (!pair) break;
      cv::Mat left = pair->left, right = pair->right;
      if (calib) {
        if (calib->image_size.area() > 0 && calib->image_size != left.size()) {
          std::cerr << me << "the calibration is for another image size than the frames.\n";
          return kExitInput;
        }
        calib->image_size = left.size();
        if (!rectifier) {
          if (!calib->has_rectification()) stereo::compute_rectification(*calib);
          rectifier.emplace(*calib);
        }
        rectifier->rectify(pair->left, pair->right, left, right);
      }
      std::vector<cv::Rect2d> candidates;
      if (detector) {
        for (const auto& d : detector->detect(left)) candidates.push_back(d.box_in_image);
      } else {
        for (const auto& r : boxes[frame])
          if (o->id < 0 || r.id == o->id) candidates.push_back(r.box_in_image);
      }
      if (candidates.empty()) {
        std::cerr << me << "frame " << frame << ": no reference object box; the frame is skipped\n";
        rows.push_back({std::nan(""), 0, 0, 0, 0});
        continue;
      }
      const cv::Rect2d box = *std::max_element(
          candidates.begin(), candidates.end(),
          [](const cv::Rect2d& a, const cv::Rect2d& b) { return a.area() < b.area(); });
      cv::Mat lg, rg;
      cv::cvtColor(left, lg, cv::COLOR_BGR2GRAY);
      cv::cvtColor(right, rg, cv::COLOR_BGR2GRAY);
      const stereo::StereoMatch m = stereo::match_in_right(lg, rg, box, match);
      if (!m.matched) {
        std::cerr << me << "frame " << frame << ": unmatched (" << m.reason << "); skipped\n";
        rows.push_back({std::nan(""), 0, 0, 0, 0});
        continue;
      }
      rows.push_back({m.disparity_px, m.disparity_paper_px, box.width, box.height, m.score});
    }
    if (rows.empty() || rows.size() % o->distances.size()) {
      std::cerr << me << "read " << rows.size() << " frames for " << o->distances.size()
                << " distances; give one distance per frame or per equal group of frames.\n";
      return kExitUsage;
    }
    const size_t group = rows.size() / o->distances.size();
    std::ofstream out(o->output);
    if (!out) {
      std::cerr << me << "cannot write " << o->output << "\n";
      return kExitOutput;
    }
    out << kCsvHeader << "\n";
    int written = 0;
    for (size_t g = 0; g < o->distances.size(); ++g) {
      Row sum{0, 0, 0, 0, 0};
      int n = 0;
      for (size_t i = g * group; i < (g + 1) * group; ++i) {
        if (!std::isfinite(rows[i].disparity)) continue;
        sum.disparity += rows[i].disparity;
        sum.paper += rows[i].paper;
        sum.w += rows[i].w;
        sum.h += rows[i].h;
        sum.score += rows[i].score;
        ++n;
      }
      if (n == 0) continue;
      const double d = o->disparity == "paper" ? sum.paper / n : sum.disparity / n;
      out << fixed(o->distances[g], 1) << "," << fixed(d, 4) << "," << fixed(sum.w / n, 2) << ","
          << fixed(sum.h / n, 2) << "," << object->width << "," << object->height << ","
          << fixed(sum.paper / n, 2) << "," << fixed(sum.score / n, 3) << "\n";
      ++written;
    }
    std::cout << "wrote " << written << " reference samples to " << o->output << "\n";
    return written == int(o->distances.size()) ? kExitOk : kExitPartial;
  };
}

const bool registered_fit =
    register_command({"stereo fit", "Fit the linear or mlp distance model on stereo collect's CSV",
                      &setup_stereo_fit});
const bool registered_collect = register_command(
    {"stereo collect", "Record the reference object's disparity and box size at known distances",
     &setup_stereo_collect});

}  // namespace
}  // namespace camruler::app
