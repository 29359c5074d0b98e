#include "track_options.h"

namespace camruler::app {

void add_track_options(CLI::App& sub, TrackArgs& a) {
  sub.add_option("VIDEO", a.video_positional,
                 "Video file (frames for --model, for BoT-SORT's "
                 "camera-motion compensation, for --annotated)");
  sub.add_option("--video", a.video, "Same as VIDEO");
  sub.add_option("--model", a.model, "YOLOv8/YOLO11 ONNX detect model to run on every frame");
  sub.add_option("--detections", a.detections,
                 "Detections as MOT text (frame,id,x,y,w,h,score,...), instead of --model");
  sub.add_option("--tracker", a.tracker,
                 "bytetrack, botsort (default) or an Ultralytics tracker YAML file");
  sub.add_option("--output,-o", a.output, "MOT text output file ('-': standard output)");
  sub.add_option("--annotated", a.annotated, "Write the video with the tracks drawn (.avi/.mp4)");
  sub.add_option("--fps", a.fps,
                 "Frame rate (default: the video's, else 30); scales "
                 "track_buffer")
      ->check(CLI::Range(0.1, 1000.0));
  sub.add_option("--conf", a.conf, "Detector confidence threshold (--model)")
      ->check(CLI::Range(0.0, 1.0));
  sub.add_option("--imgsz", a.imgsz, "Detector input size, multiple of 32 (--model)");
}

}  // namespace camruler::app
