// `camruler stereo collect`: records the reference object's disparity and box size at known
// distances (stereo/reference_collection.h) and writes the reference CSV that `stereo fit` reads.
#include "command.h"
#include "exit_codes.h"
#include "stereo_common.h"
#include "stereo_input.h"

#include "camruler/detect/yolo_detector.h"
#include "camruler/io/mot_io.h"
#include "camruler/io/stereo_calibration_io.h"
#include "camruler/io/stereo_reference_csv.h"
#include "camruler/stereo/board_calibration.h"
#include "camruler/stereo/rectifier.h"
#include "camruler/stereo/reference_collection.h"

#include <opencv2/imgproc.hpp>

#include <fstream>
#include <iostream>
#include <map>

namespace camruler::app {
namespace {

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
      if (const std::string* e = read ? nullptr : &read.error().message) {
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
    const auto disparity = stereo::parse_disparity_kind(o->disparity);
    if (!disparity) {
      std::cerr << me << "--disparity is subpixel or paper.\n";
      return kExitUsage;
    }
    std::vector<stereo::ReferenceFrame> frames;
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
      cv::Mat lg, rg;
      cv::cvtColor(left, lg, cv::COLOR_BGR2GRAY);
      cv::cvtColor(right, rg, cv::COLOR_BGR2GRAY);
      frames.push_back(stereo::measure_reference_frame(lg, rg, candidates, match));
      if (!frames.back().matched)
        std::cerr << me << "frame " << frame << ": " << frames.back().reason << "; skipped\n";
    }
    const auto records = stereo::average_reference_frames(frames, o->distances, object->width,
                                                          object->height, *disparity);
    if (!records) {
      std::cerr << me << "read " << frames.size() << " frames for " << o->distances.size()
                << " distances; give one distance per frame or per equal group of frames.\n";
      return kExitUsage;
    }
    std::ofstream out(o->output);
    if (!out) {
      std::cerr << me << "cannot write " << o->output << "\n";
      return kExitOutput;
    }
    io::write_reference_csv(out, *records);
    const int written = int(records->size());
    std::cout << "wrote " << written << " reference samples to " << o->output << "\n";
    return written == int(o->distances.size()) ? kExitOk : kExitPartial;
  };
}

const bool registered_collect = register_command(
    {"stereo collect", "Record the reference object's disparity and box size at known distances",
     &setup_stereo_collect});

}  // namespace
}  // namespace camruler::app
