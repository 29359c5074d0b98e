// `camruler stereo run`: per frame, optional undistortion and rectification, detection on the left
// frame (YOLO, or supplied MOT-challenge boxes), track IDs, NCC matching in the right frame, and
// distance, width and height of every object; one JSON line per frame (or an annotated video),
// then a summary line with frames per second and per-stage latency.
#include "command.h"
#include "exit_codes.h"
#include "stereo_common.h"
#include "stereo_input.h"

#include "camruler/detect/frame_parallel_detector.h"
#include "camruler/detect/letterbox.h"
#include "camruler/detect/yolo_detector.h"
#include "camruler/io/mot_io.h"
#include "camruler/io/stereo_calibration_io.h"
#include "camruler/io/stereo_model_io.h"
#include "camruler/stereo/board_calibration.h"
#include "camruler/stereo/box_occlusion.h"
#include "camruler/stereo/distance_model.h"
#include "camruler/stereo/ncc_matcher.h"
#include "camruler/stereo/rectifier.h"
#include "camruler/track/track_smoother.h"
#include "camruler/track/tracker.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <chrono>
#include <deque>
#include <filesystem>
#include <fstream>
#include <future>
#include <iostream>
#include <map>

namespace camruler::app {
namespace {

struct Options {
  std::string left, right, sbs, calib;
  bool no_rectify = false;
  std::string boxes, model;
  int imgsz = 480;
  bool square = false;
  float conf = 0.25f;
  int detect_every = 1;
  int detect_workers = 2;
  std::string tracker = "botsort";
  std::string distance_model = "pinhole";
  double focal_px = 0, baseline_mm = 0;
  std::string method = "patches";
  int band_px = -1;
  double min_score = 0.5;
  double max_disparity = 0;
  std::string disparity = "subpixel";
  std::string video, output;
  long max_frames = 0;
  int smooth = 0;
};

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

nlohmann::json box_json(const cv::Rect2d& b) {
  auto r2 = [](double v) { return std::round(v * 100) / 100; };
  return {r2(b.x), r2(b.y), r2(b.width), r2(b.height)};
}

struct Object {
  int id = -1;
  detect::Detection detection;
};

RunFn setup_stereo_run(CLI::App& sub) {
  auto o = std::make_shared<Options>();
  sub.add_option("--left", o->left,
                 "left frames: video, image glob/folder, camera index or /dev/videoN");
  sub.add_option("--right", o->right, "right frames, same kinds");
  sub.add_option("--sbs", o->sbs, "one side-by-side stereo stream instead of --left/--right");
  sub.add_option("--calib", o->calib,
                 "stereo calibration (camruler stereo calibrate, OpenCV YAML)");
  sub.add_flag("--no-rectify", o->no_rectify, "use the frames as they are even with --calib");
  sub.add_option("--boxes", o->boxes,
                 "left boxes, MOT-challenge text (frame,id,x,y,w,h,score,...)");
  sub.add_option("--model", o->model, "YOLO ONNX model for detection on the left frames");
  sub.add_option("--imgsz", o->imgsz, "detector input size (the longer side)")
      ->capture_default_str();
  sub.add_flag("--square", o->square,
               "run the detector on imgsz x imgsz; default: the frames' aspect (640x480 at 480: "
               "480x384, as Ultralytics' predictor), the same boxes for a fifth less work");
  sub.add_option("--conf", o->conf, "detector confidence threshold")->capture_default_str();
  sub.add_option("--detect-workers", o->detect_workers,
                 "frames detected at once, one per core (each network single-threaded; 1: one "
                 "frame at a time on all cores); more frames per second for one frame of latency")
      ->capture_default_str();
  sub.add_option("--detect-every", o->detect_every,
                 "run the detector every N frames; the tracker carries boxes in between")
      ->capture_default_str();
  sub.add_option("--tracker", o->tracker, "botsort, bytetrack or none (per-frame ids)")
      ->capture_default_str();
  sub.add_option("--distance-model", o->distance_model,
                 "pinhole (from --calib or --focal/--baseline) or a model file from stereo fit")
      ->capture_default_str();
  sub.add_option("--focal", o->focal_px, "focal length in px for pinhole without --calib");
  sub.add_option("--baseline", o->baseline_mm, "baseline in mm for pinhole without --calib");
  sub.add_option("--method", o->method,
                 "NCC matching: patches (a grid of patches on the object, the whole box where "
                 "too few match) or box (the paper's whole box)")
      ->capture_default_str();
  sub.add_option("--band", o->band_px,
                 "rows searched above and below (default 3 rectified, 5% of the height otherwise)");
  sub.add_option("--min-score", o->min_score, "NCC score gate")->capture_default_str();
  sub.add_option("--max-disparity", o->max_disparity,
                 "largest disparity searched, px (0: to the image edge)");
  sub.add_option("--disparity", o->disparity,
                 "what feeds the model: subpixel or paper (|x_min_l - x_min_r|)")
      ->capture_default_str();
  sub.add_option("--video", o->video, "write an annotated left video here");
  sub.add_option("-o,--output", o->output, "write the JSON lines here instead of stdout");
  sub.add_option("--smooth", o->smooth,
                 "also report each id's median distance and size over its last N frames (0: off)");
  sub.add_option("--max-frames", o->max_frames,
                 "stop after this many frames (cameras run until stopped)");
  return [o]() -> int {
    const char* me = "camruler stereo run: ";
    // --- options ---
    if (o->sbs.empty() == (o->left.empty() && o->right.empty()) ||
        (o->sbs.empty() && (o->left.empty() || o->right.empty()))) {
      std::cerr << me << "give --left and --right, or --sbs.\n";
      return kExitUsage;
    }
    if (o->boxes.empty() == o->model.empty()) {
      std::cerr << me << "give exactly one of --boxes FILE or --model FILE.\n";
      return kExitUsage;
    }
    stereo::MatchOptions match;
    if (o->method == "box")
      match.method = stereo::MatchMethod::kWholeBox;
    else if (o->method == "patches")
      match.method = stereo::MatchMethod::kPatches;
    else {
      std::cerr << me << "--method is box or patches.\n";
      return kExitUsage;
    }
    if (o->disparity != "subpixel" && o->disparity != "paper") {
      std::cerr << me << "--disparity is subpixel or paper.\n";
      return kExitUsage;
    }
    if (o->detect_workers < 1 || o->detect_workers > 16) {
      std::cerr << me << "--detect-workers must be 1 to 16.\n";
      return kExitUsage;
    }
    if (o->detect_every < 1 || !(o->min_score >= -1 && o->min_score <= 1)) {
      std::cerr << me << "--detect-every must be at least 1 and --min-score in [-1, 1].\n";
      return kExitUsage;
    }
    match.min_score = o->min_score;
    match.max_disparity_px = o->max_disparity;
    // --- calibration and model ---
    std::optional<stereo::StereoCalibration> calib;
    if (!o->calib.empty()) {
      auto read = io::read_stereo_calibration(o->calib);
      if (auto* e = std::get_if<std::string>(&read)) {
        std::cerr << me << *e << "\n";
        return kExitInput;
      }
      calib = std::get<stereo::StereoCalibration>(read);
      if (calib->translation_right_from_left.empty() || calib->rotation_right_from_left.empty()) {
        std::cerr << me << o->calib << " lacks the extrinsics R and T.\n";
        return kExitInput;
      }
    }
    const bool rectify = calib && !o->no_rectify;
    stereo::DistanceModel model;
    if (o->distance_model == "pinhole") {
      if (calib) {
        const double f = rectify ? std::nan("") : calib->left_camera_matrix.at<double>(0, 0);
        model = stereo::DistanceModel::pinhole(f, calib->baseline());  // f set after rectification
      } else if (o->focal_px > 0 && o->baseline_mm > 0) {
        model = stereo::DistanceModel::pinhole(o->focal_px, o->baseline_mm);
      } else {
        std::cerr << me << "the pinhole model needs --calib, or --focal and --baseline.\n";
        return kExitUsage;
      }
    } else {
      auto read = io::read_distance_model(o->distance_model);
      if (auto* e = std::get_if<std::string>(&read)) {
        std::cerr << me << *e << "\n";
        return kExitModel;
      }
      model = std::get<stereo::DistanceModel>(read);
    }
    // --- detections ---
    std::map<int, std::vector<Object>> supplied;
    std::unique_ptr<detect::YoloDetector> detector;       // --detect-workers 1
    std::unique_ptr<detect::FrameParallelDetector> pool;  // more
    if (!o->boxes.empty()) {
      auto read = io::read_mot_file(o->boxes);
      if (auto* e = std::get_if<io::MotReadError>(&read)) {
        std::cerr << me << e->message << "\n";
        return kExitInput;
      }
      for (const io::MotRecord& r : std::get<std::vector<io::MotRecord>>(read)) {
        Object obj;
        obj.id = r.id;
        obj.detection.box_in_image = r.box_in_image;
        obj.detection.score = float(r.score);
        obj.detection.class_id = r.extra[0] >= 0 ? int(r.extra[0]) : 0;
        supplied[r.frame].push_back(obj);
      }
    }
    // The detector is made at the first frame, when its aspect is known (see --square).
    auto make_detector = [&](cv::Size frame_size, std::string* why) -> bool {
      detect::YoloOptions yo;
      yo.model_path = o->model;
      yo.input_size = o->imgsz;
      if (!o->square) {
        const cv::Size input = detect::rect_input_size(frame_size, o->imgsz);
        yo.input_size = input.width;
        yo.input_height = input.height;
      }
      yo.conf_threshold = o->conf;
      if (o->detect_workers == 1) {
        detector = detect::YoloDetector::create(yo, why);
        return detector != nullptr;
      }
      pool = detect::FrameParallelDetector::create(yo, o->detect_workers, why);
      return pool != nullptr;
    };
    auto class_names = [&]() -> const std::vector<std::string>& {
      return pool ? pool->class_names() : detector->class_names();
    };
    std::unique_ptr<track::MultiObjectTracker> tracker;
    if (o->tracker != "none") {
      auto config = track::builtin_tracker_config(o->tracker);
      if (!config) {
        std::cerr << me << "--tracker is botsort, bytetrack or none.\n";
        return kExitUsage;
      }
      tracker = track::make_tracker(*config);
    }
    // --- frames ---
    std::string error;
    auto source = o->sbs.empty() ? StereoSource::open_pair(o->left, o->right, error)
                                 : StereoSource::open_side_by_side(o->sbs, error);
    if (!source) {
      std::cerr << me << error << "\n";
      return kExitInput;
    }
    std::ofstream file;
    if (!o->output.empty()) {
      file.open(o->output);
      if (!file) {
        std::cerr << me << "cannot write " << o->output << "\n";
        return kExitOutput;
      }
    }
    std::ostream& out = o->output.empty() ? std::cout : file;
    std::optional<stereo::Rectifier> rectifier;
    cv::VideoWriter writer;
    std::map<std::string, double> total_ms{{"capture", 0}, {"rectify", 0}, {"detect", 0},
                                           {"track", 0},   {"match", 0},   {"model", 0}};
    std::optional<track::TrackValueSmoother> smooth_distance, smooth_width, smooth_height;
    if (o->smooth > 0) {
      track::SmootherOptions so;
      so.window = o->smooth;
      smooth_distance.emplace(so);
      smooth_width.emplace(so);
      smooth_height.emplace(so);
    }
    std::vector<track::TrackedObject> carried;  // tracks of the last detection frame
    long frames = 0, matched_total = 0, unmatched_total = 0;
    const auto start = Clock::now();
    // What the first frame's size decides: the calibration check, rectification, the detector.
    auto first_frame_setup = [&](cv::Size size) -> int {
      if (calib) {
        if (calib->image_size.area() > 0 && calib->image_size != size) {
          std::cerr << me << "the calibration " << o->calib << " is for " << calib->image_size.width
                    << "x" << calib->image_size.height << " images but the frames are "
                    << size.width << "x" << size.height << "; calibrate at this size.\n";
          return kExitInput;
        }
        calib->image_size = size;
        if (rectify) {
          if (!calib->has_rectification()) stereo::compute_rectification(*calib);
          rectifier.emplace(*calib);
          if (o->distance_model == "pinhole") model.focal_px = calib->focal_px();
        }
      }
      if (o->boxes.empty()) {
        std::string why;
        if (!make_detector(size, &why)) {
          std::cerr << me << why << "\n";
          return kExitModel;
        }
      }
      match.band_px =
          o->band_px >= 0 ? o->band_px : (rectify || !calib ? 3 : std::max(3, size.height / 20));
      return 0;
    };
    // Frames are read, rectified and (with --detect-workers > 1) handed to the detectors ahead
    // of the one being tracked and measured, so that several are detected at once.
    struct Ahead {
      cv::Mat left, right;
      std::optional<std::future<std::vector<detect::Detection>>> detections;
    };
    std::deque<Ahead> ahead;
    long read = 0;
    bool source_done = false;
    const std::size_t lookahead =
        o->boxes.empty() && o->detect_workers > 1
            ? std::size_t(o->detect_workers) * std::size_t(o->detect_every)
            : 1;
    // Reads until `lookahead` frames wait; 0, or the exit code of a failure.
    auto read_ahead = [&]() -> int {
      while (!source_done && ahead.size() < lookahead) {
        if (o->max_frames > 0 && read >= o->max_frames) {
          source_done = true;
          break;
        }
        auto t = Clock::now();
        auto pair = source->next(error);
        if (!error.empty()) {
          std::cerr << me << error << "\n";
          return kExitInput;
        }
        if (!pair) {
          source_done = true;
          break;
        }
        total_ms["capture"] += ms_since(t);
        ++read;
        const cv::Size size = pair->left.size();
        if (read == 1) {
          if (const int code = first_frame_setup(size)) return code;
        }
        t = Clock::now();
        Ahead next{pair->left, pair->right, std::nullopt};
        if (rectifier) rectifier->rectify(pair->left, pair->right, next.left, next.right);
        total_ms["rectify"] += ms_since(t);
        if (pool && (read - 1) % o->detect_every == 0) next.detections = pool->submit(next.left);
        ahead.push_back(std::move(next));
      }
      return 0;
    };
    for (;;) {
      if (const int code = read_ahead()) return code;
      if (ahead.empty()) break;
      Ahead current = std::move(ahead.front());
      ahead.pop_front();
      ++frames;
      const cv::Mat& left = current.left;
      const cv::Mat& right = current.right;
      const cv::Size size = left.size();
      // Detection (or supplied boxes) and ids. With detectors ahead, "detect" is the wait.
      std::vector<Object> objects;
      auto t = Clock::now();
      std::vector<detect::Detection> detections;
      bool detected = false;
      if (current.detections) {
        detections = current.detections->get();
        detected = true;
      } else if (detector && (frames - 1) % o->detect_every == 0) {
        detections = detector->detect(left);
        detected = true;
      }
      total_ms["detect"] += ms_since(t);
      t = Clock::now();
      if (!o->boxes.empty()) {
        const auto it = supplied.find(int(frames));
        if (it != supplied.end()) objects = it->second;
        bool all_ids = true;
        for (const Object& obj : objects) all_ids &= obj.id >= 0;
        if (!all_ids && tracker) {  // detections without ids: track them
          for (const Object& obj : objects) detections.push_back(obj.detection);
          objects.clear();
          for (const auto& tr : tracker->update(detections, left))
            objects.push_back({tr.track_id, tr.detection_index >= 0
                                                ? detections[size_t(tr.detection_index)]
                                                : detect::Detection{tr.box_in_image, tr.class_id,
                                                                    tr.class_name, tr.score}});
        } else if (!all_ids) {
          for (size_t i = 0; i < objects.size(); ++i) objects[i].id = int(i + 1);
        }
      } else if (detected) {
        if (tracker) {
          carried = tracker->update(detections, left);
          for (const auto& tr : carried)
            objects.push_back({tr.track_id, tr.detection_index >= 0
                                                ? detections[size_t(tr.detection_index)]
                                                : detect::Detection{tr.box_in_image, tr.class_id,
                                                                    tr.class_name, tr.score}});
        } else {
          for (size_t i = 0; i < detections.size(); ++i)
            objects.push_back({int(i + 1), detections[i]});
        }
      } else {
        // Between detection frames the tracks move on with their Kalman velocity.
        for (auto& tr : carried) {
          tr.box_in_image.x += tr.velocity_px_per_frame.x;
          tr.box_in_image.y += tr.velocity_px_per_frame.y;
          objects.push_back({tr.track_id, detect::Detection{tr.box_in_image, tr.class_id,
                                                            tr.class_name, tr.score}});
        }
      }
      if (detector || pool)
        for (Object& obj : objects)
          if (obj.detection.class_name.empty() && obj.detection.class_id >= 0 &&
              size_t(obj.detection.class_id) < class_names().size())
            obj.detection.class_name = class_names()[size_t(obj.detection.class_id)];
      total_ms["track"] += ms_since(t);
      // Matching and the model.
      t = Clock::now();
      cv::Mat lg, rg;
      cv::cvtColor(left, lg, cv::COLOR_BGR2GRAY);
      cv::cvtColor(right, rg, cv::COLOR_BGR2GRAY);
      // With --method patches the boxes of one frame occlude each other (box_occlusion.h).
      std::vector<cv::Rect2d> boxes;
      for (const Object& obj : objects) boxes.push_back(obj.detection.box_in_image);
      const std::vector<stereo::StereoMatch> matches =
          stereo::match_boxes_in_right(lg, rg, boxes, match);
      total_ms["match"] += ms_since(t);
      t = Clock::now();
      nlohmann::json line;
      line["frame"] = frames;
      line["objects"] = nlohmann::json::array();
      std::vector<std::string> labels;
      for (size_t i = 0; i < objects.size(); ++i) {
        const Object& obj = objects[i];
        const stereo::StereoMatch& m = matches[i];
        nlohmann::json j;
        j["id"] = obj.id;
        j["class"] = obj.detection.class_name.empty() ? std::to_string(obj.detection.class_id)
                                                      : obj.detection.class_name;
        j["score"] = std::round(double(obj.detection.score) * 1000) / 1000;
        j["box_left"] = box_json(obj.detection.box_in_image);
        j["matched"] = m.matched;
        j["match_score"] = std::round(m.score * 1000) / 1000;
        std::string label = "#" + std::to_string(obj.id);
        if (m.matched) {
          ++matched_total;
          j["matched_by"] = m.matched_by;
          j["box_right"] = box_json(m.box_in_right);
          j["disparity_px"] = std::round(m.disparity_px * 1000) / 1000;
          j["disparity_paper_px"] = m.disparity_paper_px;
          const double d = o->disparity == "paper" ? m.disparity_paper_px : m.disparity_px;
          if (auto e = model.estimate(d, obj.detection.box_in_image.width,
                                      obj.detection.box_in_image.height)) {
            j["distance_mm"] = std::round(e->distance_mm * 10) / 10;
            j["width_mm"] = std::round(e->width_mm * 10) / 10;
            j["height_mm"] = std::round(e->height_mm * 10) / 10;
            if (smooth_distance && obj.id >= 0) {
              const int f = int(frames);
              j["distance_smoothed_mm"] =
                  std::round(*smooth_distance->update(obj.id, f, e->distance_mm) * 10) / 10;
              j["width_smoothed_mm"] =
                  std::round(*smooth_width->update(obj.id, f, e->width_mm) * 10) / 10;
              j["height_smoothed_mm"] =
                  std::round(*smooth_height->update(obj.id, f, e->height_mm) * 10) / 10;
            }
            label += " " + fixed(e->distance_mm / 10, 0) + "cm " + fixed(e->width_mm / 10, 0) +
                     "x" + fixed(e->height_mm / 10, 0);
          } else {
            j["reason"] = "the model has no distance for this disparity";
          }
        } else {
          ++unmatched_total;
          j["reason"] = m.reason;
          label += " unmatched";
        }
        labels.push_back(label);
        line["objects"].push_back(j);
      }
      if (smooth_distance) {
        smooth_distance->forget_stale(int(frames));
        smooth_width->forget_stale(int(frames));
        smooth_height->forget_stale(int(frames));
      }
      total_ms["model"] += ms_since(t);
      out << line.dump() << "\n";
      if (!o->video.empty()) {
        if (!writer.isOpened()) {
          writer.open(o->video, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), 30, size);
          if (!writer.isOpened()) {
            std::cerr << me << "cannot write the video " << o->video << "\n";
            return kExitOutput;
          }
        }
        cv::Mat canvas = left.clone();
        for (size_t i = 0; i < objects.size(); ++i) {
          const cv::Scalar color =
              matches[i].matched ? cv::Scalar(0, 200, 0) : cv::Scalar(0, 0, 230);
          cv::rectangle(canvas, objects[i].detection.box_in_image, color, 2);
          const cv::Point at(int(objects[i].detection.box_in_image.x),
                             std::max(12, int(objects[i].detection.box_in_image.y) - 4));
          cv::putText(canvas, labels[i], at, cv::FONT_HERSHEY_SIMPLEX, 0.5, color, 1, cv::LINE_AA);
        }
        writer.write(canvas);
      }
    }
    const double wall_ms = ms_since(start);
    nlohmann::json summary;
    summary["frames"] = frames;
    summary["fps"] = frames > 0 ? std::round(frames / (wall_ms / 1000) * 10) / 10 : 0;
    summary["objects_matched"] = matched_total;
    summary["objects_unmatched"] = unmatched_total;
    for (const auto& [stage, ms] : total_ms)
      summary["latency_ms"][stage] = frames ? std::round(ms / double(frames) * 100) / 100 : 0;
    out << nlohmann::json{{"summary", summary}}.dump() << "\n";
    if (frames == 0) {
      std::cerr << me << "no frames were read.\n";
      return kExitInput;
    }
    return kExitOk;
  };
}

const bool registered = register_command(
    {"stereo run", "Measure distance, width and height of detected objects in stereo frames",
     &setup_stereo_run});

}  // namespace
}  // namespace camruler::app
