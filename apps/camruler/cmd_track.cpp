// `camruler track`: multi-object tracking (ByteTrack / BoT-SORT, docs/TRACKING.md) of a video with
// a YOLO model, or of detections from any detector given as a MOT-challenge text file; writes
// MOT text (frame,id,x,y,w,h,score,-1,-1,-1) and optionally an annotated video.
#include "command.h"
#include "exit_codes.h"
#include "track_options.h"

#include "camruler/detect/yolo_detector.h"
#include "camruler/io/mot_io.h"
#include "camruler/io/mot_tracks.h"
#include "camruler/io/tracker_file.h"
#include "camruler/media/opencv_media_loader.h"
#include "camruler/media/video_capture.h"
#include "camruler/media/video_writer.h"
#include "camruler/track/track_drawing.h"
#include "camruler/track/tracker.h"
#include "camruler/track/tracking_session.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

namespace camruler::app {
namespace {

int run_track(const TrackArgs& a) {
  std::string video = a.video.empty() ? a.video_positional : a.video;
  if (!a.video.empty() && !a.video_positional.empty() && a.video != a.video_positional) {
    std::cerr << "camruler: give the video once (as VIDEO or --video).\n";
    return kExitUsage;
  }
  if (a.model.empty() == a.detections.empty()) {
    std::cerr << "camruler: track needs exactly one of --model (run YOLO on the video) or "
                 "--detections (a MOT text file).\n";
    return kExitUsage;
  }
  if (!a.model.empty() && video.empty()) {
    std::cerr << "camruler: --model needs a VIDEO to run on.\n";
    return kExitUsage;
  }
  if (!a.annotated.empty() && video.empty()) {
    std::cerr << "camruler: --annotated needs the video (VIDEO or --video).\n";
    return kExitUsage;
  }
  io::TrackerFileLoad tracker_file = io::load_tracker_file(a.tracker);
  for (const std::string& w : tracker_file.warnings) std::cerr << "camruler: " << w << "\n";
  if (!tracker_file.config) {
    std::cerr << "camruler: " << tracker_file.error << "\n";
    return tracker_file.not_a_file ? kExitUsage : kExitInput;
  }
  std::optional<track::TrackerConfig> config = tracker_file.config;

  // Inputs.
  std::map<int, std::vector<detect::Detection>> supplied;
  int last_supplied_frame = 0;
  if (!a.detections.empty()) {
    auto read = io::read_mot_file(a.detections);
    if (auto* e = std::get_if<io::MotReadError>(&read)) {
      std::cerr << "camruler: " << e->message << "\n";
      return kExitInput;
    }
    supplied = io::detections_by_frame(std::get<0>(read));
    if (!supplied.empty()) last_supplied_frame = std::max(0, supplied.rbegin()->first);
  }
  media::VideoCapture capture;
  if (!video.empty()) {
    if (!std::filesystem::exists(video)) {
      std::cerr << "camruler: video " << video << " does not exist.\n";
      return kExitInput;
    }
    if (!capture.open(video) && !media::opencv_media_problem().empty()) {
      std::cerr << "camruler: " << media::opencv_media_problem() << ".\n";
      return kExitInput;
    }
    if (!capture.isOpened()) {
      std::cerr << "camruler: cannot open video " << video
                << " (not a video, or a codec OpenCV's FFmpeg backend lacks).\n";
      return kExitInput;
    }
  }
  double fps = a.fps;
  if (fps <= 0 && capture.isOpened()) fps = capture.get(cv::CAP_PROP_FPS);
  if (!(fps > 0 && fps < 1000)) fps = 30;
  config->frame_rate = fps;
  if (config->tracker_type == track::TrackerType::kBotSort &&
      config->gmc_method != track::GmcMethod::kNone && !capture.isOpened()) {
    std::cerr << "camruler: note: no --video, so BoT-SORT runs without camera-motion "
                 "compensation.\n";
  }
  std::unique_ptr<detect::YoloDetector> detector;
  if (!a.model.empty()) {
    detect::YoloOptions options;
    options.model_path = a.model;
    options.conf_threshold = a.conf;
    options.input_size = a.imgsz;
    std::string error;
    detector = detect::YoloDetector::create(options, &error);
    if (!detector) {
      std::cerr << "camruler: " << error << "\n";
      return kExitModel;
    }
  }
  // Outputs.
  std::ofstream out_file;
  if (a.output != "-") {
    out_file.open(a.output, std::ios::binary | std::ios::trunc);
    if (!out_file) {
      std::cerr << "camruler: cannot write " << a.output << ".\n";
      return kExitOutput;
    }
  }
  std::ostream& out = a.output == "-" ? std::cout : out_file;
  media::VideoWriter writer;

  track::TrackingSession session(*config);
  for (int frame_no = 1;; ++frame_no) {
    cv::Mat frame;
    if (capture.isOpened()) {
      if (!capture.read(frame) || frame.empty()) break;
    } else if (frame_no > last_supplied_frame) {
      break;
    }
    std::vector<detect::Detection> dets;
    if (detector) {
      dets = detector->detect(frame);
    } else if (auto it = supplied.find(frame_no); it != supplied.end()) {
      dets = it->second;
    }
    const std::vector<track::TrackedObject> objects = session.update(dets, frame);
    out << io::format_mot(io::tracked_records(frame_no, objects));
    if (!a.annotated.empty()) {
      if (!writer.isOpened()) {
        const std::string ext = std::filesystem::path(a.annotated).extension().string();
        const int fourcc = ext == ".mp4" ? media::VideoWriter::fourcc('m', 'p', '4', 'v')
                                         : media::VideoWriter::fourcc('M', 'J', 'P', 'G');
        if (!writer.open(a.annotated, fourcc, fps, frame.size())) {
          std::cerr << "camruler: cannot write the annotated video " << a.annotated
                    << " (use .avi or .mp4).\n";
          return kExitOutput;
        }
      }
      cv::Mat drawn = frame.clone();
      track::draw_tracks(drawn, objects);
      writer.write(drawn);
    }
  }
  const int frames = session.frames();
  if (capture.isOpened() && last_supplied_frame > frames) {
    std::cerr << "camruler: warning: " << a.detections << " has detections up to frame "
              << last_supplied_frame << " but the video has " << frames << " frames.\n";
  }
  out.flush();
  if (!out) {
    std::cerr << "camruler: writing " << a.output << " failed.\n";
    return kExitOutput;
  }
  std::cerr << "camruler: " << track::tracker_type_name(config->tracker_type) << ": " << frames
            << " frames, highest track ID " << session.highest_track_id() << ", "
            << session.mean_update_ms() << " ms/frame tracker update\n";
  return kExitOk;
}

RunFn setup_track(CLI::App& sub) {
  auto a = std::make_shared<TrackArgs>();
  add_track_options(sub, *a);
  return [a] { return run_track(*a); };
}

const bool registered = register_command(
    {"track", "Track objects across video frames (ByteTrack / BoT-SORT), MOT text output",
     &setup_track});

}  // namespace
}  // namespace camruler::app
