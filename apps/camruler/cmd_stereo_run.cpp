// `camruler stereo run`: the stereo pipeline (stereo/stereo_pipeline.h) on frame pairs from
// videos, image sequences, cameras or one side-by-side stream; one JSON line per frame (or an
// annotated video), then a summary line with frames per second and per-stage latency. This file
// only turns flags into options and wires the sources and sinks.
#include "command.h"
#include "exit_codes.h"
#include "stereo_input.h"
#include "stereo_run_output.h"

#include "camruler/io/mot_io.h"
#include "camruler/io/stereo_calibration_io.h"
#include "camruler/io/stereo_model_io.h"
#include "camruler/stereo/stereo_pipeline.h"

#include <chrono>
#include <fstream>
#include <iostream>

namespace camruler::app {
namespace {

struct Options {
  std::string left, right, sbs, calib;
  bool no_rectify = false;
  std::string boxes, model;
  stereo::DetectorObjects detector;
  std::string distance_model = "pinhole";
  double focal_px = 0, baseline_mm = 0;
  std::string method = "patches", disparity = "subpixel";
  std::string video, output;
  long max_frames = 0;
  stereo::StereoPipelineOptions pipeline;
};

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

const char* const kMe = "camruler stereo run: ";

int fail(int code, const std::string& message) {
  std::cerr << kMe << message << "\n";
  return code;
}

// A bad input is the calibration file's (its size or its missing extrinsics).
int fail(const stereo::PipelineError& e, const std::string& calib) {
  return fail(exit_code_of(e.status),
              (e.status == Status::kBadInput ? calib + ": " : "") + e.message + ".");
}

void add_flags(CLI::App& sub, Options& o) {
  stereo::StereoPipelineOptions& p = o.pipeline;
  sub.add_option("--left", o.left,
                 "left frames: video, image glob/folder, camera index or /dev/videoN");
  sub.add_option("--right", o.right, "right frames, same kinds");
  sub.add_option("--sbs", o.sbs, "one side-by-side stereo stream instead of --left/--right");
  sub.add_option("--calib", o.calib, "stereo calibration (camruler stereo calibrate, OpenCV YAML)");
  sub.add_flag("--no-rectify", o.no_rectify, "use the frames as they are even with --calib");
  sub.add_option("--boxes", o.boxes, "left boxes, MOT-challenge text (frame,id,x,y,w,h,score,...)");
  sub.add_option("--model", o.model, "YOLO ONNX model for detection on the left frames");
  sub.add_option("--imgsz", o.detector.input_size, "detector input size (the longer side)")
      ->capture_default_str();
  sub.add_flag("--square", o.detector.square,
               "run the detector on imgsz x imgsz; default: the frames' aspect (640x480 at 480: "
               "480x384, as Ultralytics' predictor), the same boxes for a fifth less work");
  sub.add_option("--conf", o.detector.conf_threshold, "detector confidence threshold")
      ->capture_default_str();
  sub.add_option("--detect-workers", p.detect_workers,
                 "frames detected at once, one per core (each network single-threaded; 1: one "
                 "frame at a time on all cores); more frames per second for one frame of latency")
      ->capture_default_str();
  sub.add_option("--detect-every", p.detect_every,
                 "run the detector every N frames; the tracker carries boxes in between")
      ->capture_default_str();
  sub.add_option("--tracker", p.tracker, "botsort, bytetrack or none (per-frame ids)")
      ->capture_default_str();
  sub.add_option("--distance-model", o.distance_model,
                 "pinhole (from --calib or --focal/--baseline) or a model file from stereo fit")
      ->capture_default_str();
  sub.add_option("--focal", o.focal_px, "focal length in px for pinhole without --calib");
  sub.add_option("--baseline", o.baseline_mm, "baseline in mm for pinhole without --calib");
  sub.add_option("--method", o.method,
                 "NCC matching: patches (a grid of patches on the object, the whole box where "
                 "too few match) or box (the paper's whole box)")
      ->capture_default_str();
  sub.add_option("--band", p.band_px,
                 "rows searched above and below (default 3 rectified, 5% of the height otherwise)");
  sub.add_option("--min-score", p.match.min_score, "NCC score gate")->capture_default_str();
  sub.add_option("--max-disparity", p.match.max_disparity_px,
                 "largest disparity searched, px (0: to the image edge)");
  sub.add_option("--disparity", o.disparity,
                 "what feeds the model: subpixel or paper (|x_min_l - x_min_r|)")
      ->capture_default_str();
  sub.add_option("--video", o.video, "write an annotated left video here");
  sub.add_option("-o,--output", o.output, "write the JSON lines here instead of stdout");
  sub.add_option("--smooth", p.smooth_window,
                 "also report each id's median distance and size over its last N frames (0: off)");
  sub.add_option("--max-frames", o.max_frames,
                 "stop after this many frames (cameras run until stopped)");
}

// The flags and files that become the pipeline's options: 0, or the exit code of a failure.
int complete_options(Options& o) {
  stereo::StereoPipelineOptions& p = o.pipeline;
  if (o.sbs.empty() == (o.left.empty() && o.right.empty()) ||
      (o.sbs.empty() && (o.left.empty() || o.right.empty())))
    return fail(kExitUsage, "give --left and --right, or --sbs.");
  if (o.boxes.empty() == o.model.empty())
    return fail(kExitUsage, "give exactly one of --boxes FILE or --model FILE.");
  const auto method = stereo::parse_match_method(o.method);
  if (!method) return fail(kExitUsage, "--method is box or patches.");
  p.match.method = *method;
  const auto disparity = stereo::parse_disparity_kind(o.disparity);
  if (!disparity) return fail(kExitUsage, "--disparity is subpixel or paper.");
  p.disparity = *disparity;
  if (!o.calib.empty()) {
    auto read = io::read_stereo_calibration(o.calib);
    if (!read) return fail(exit_code_of(read.status()), read.error().message);
    p.calibration = std::get<stereo::StereoCalibration>(std::move(read));
  }
  p.rectify = !o.no_rectify;
  if (o.distance_model != "pinhole") {
    auto read = io::read_distance_model(o.distance_model);
    if (auto* e = std::get_if<std::string>(&read)) return fail(kExitModel, *e);
    p.model = std::get<stereo::DistanceModel>(std::move(read));
  } else if (!p.calibration && o.focal_px > 0 && o.baseline_mm > 0) {
    p.model = stereo::DistanceModel::pinhole(o.focal_px, o.baseline_mm);
  }
  if (o.boxes.empty()) {
    o.detector.model_path = o.model;
    p.objects = o.detector;
    return kExitOk;
  }
  auto read = io::read_mot_file(o.boxes);
  if (auto* e = std::get_if<io::MotReadError>(&read)) return fail(kExitInput, e->message);
  stereo::SuppliedObjects supplied;
  for (const io::MotRecord& r : std::get<std::vector<io::MotRecord>>(read)) {
    stereo::LeftObject obj;
    obj.id = r.id;
    obj.detection.box_in_image = r.box_in_image;
    obj.detection.score = float(r.score);
    obj.detection.class_id = r.extra[0] >= 0 ? int(r.extra[0]) : 0;
    supplied.by_frame[r.frame].push_back(obj);
  }
  p.objects = std::move(supplied);
  return kExitOk;
}

int run(Options& o) {
  if (const int code = complete_options(o)) return code;
  auto made = stereo::StereoPipeline::create(o.pipeline);
  if (auto* e = std::get_if<stereo::PipelineError>(&made)) return fail(*e, o.calib);
  stereo::StereoPipeline& pipeline = std::get<stereo::StereoPipeline>(made);
  std::string error;
  auto source = o.sbs.empty() ? StereoSource::open_pair(o.left, o.right, error)
                              : StereoSource::open_side_by_side(o.sbs, error);
  if (!source) return fail(kExitInput, error);
  std::ofstream file;
  if (!o.output.empty()) {
    file.open(o.output);
    if (!file) return fail(kExitOutput, "cannot write " + o.output);
  }
  StereoRunSinks sinks(o.output.empty() ? std::cout : file, o.video);
  double capture_ms = 0;
  const auto start = Clock::now();
  for (long read = 0; o.max_frames <= 0 || read < o.max_frames; ++read) {
    const auto t = Clock::now();
    auto pair = source->next(error);
    if (!error.empty()) return fail(kExitInput, error);
    if (!pair) break;
    capture_ms += ms_since(t);
    if (auto e = pipeline.push(pair->left, pair->right)) return fail(*e, o.calib);
    while (auto frame = pipeline.next_ready())
      if (const std::string e = sinks.write(*frame); !e.empty()) return fail(kExitOutput, e);
  }
  pipeline.finish();
  while (auto frame = pipeline.next_ready())
    if (const std::string e = sinks.write(*frame); !e.empty()) return fail(kExitOutput, e);
  sinks.write_summary(pipeline, ms_since(start), capture_ms);
  if (pipeline.frames_measured() == 0) return fail(kExitInput, "no frames were read.");
  return kExitOk;
}

RunFn setup_stereo_run(CLI::App& sub) {
  auto o = std::make_shared<Options>();
  add_flags(sub, *o);
  return [o]() -> int { return run(*o); };
}

const bool registered = register_command(
    {"stereo run", "Measure distance, width and height of detected objects in stereo frames",
     &setup_stereo_run});

}  // namespace
}  // namespace camruler::app
