// What `camruler stereo run` writes: one JSON line per frame (schema in docs/STEREO.md), the
// summary line, and the annotated left frame of the video.
#pragma once

#include "camruler/media/video_writer.h"
#include "camruler/stereo/stereo_pipeline.h"

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <ostream>
#include <string>

namespace camruler::app {

// {"frame":N,"objects":[...]}: every object, with its estimate or "matched":false and a reason.
nlohmann::json stereo_frame_json(const stereo::StereoFrame& frame);

// The summary of a run: frames, frames per second over wall_ms, matched and unmatched objects,
// and the mean latency per frame of each stage (capture_ms: reading the frames).
nlohmann::json stereo_summary_json(long frames, double wall_ms, long objects_matched,
                                   long objects_unmatched, const stereo::StereoStageTimes& total,
                                   double capture_ms);

// frame.left with every box (green matched, red not) and "#id 123cm 45x67" or "#id unmatched".
cv::Mat annotated_left(const stereo::StereoFrame& frame);

// Where the frames of a run go: their JSON lines to `out`, their annotated left frames to a video
// (when video_path is set, opened at the first frame's size), and the count of matched and
// unmatched objects for the summary.
class StereoRunSinks {
 public:
  StereoRunSinks(std::ostream& out, std::string video_path)
      : out_(out), video_path_(std::move(video_path)) {}
  // Empty, or why the video cannot be written.
  std::string write(const stereo::StereoFrame& frame);
  void write_summary(const stereo::StereoPipeline& pipeline, double wall_ms, double capture_ms);

 private:
  std::ostream& out_;
  std::string video_path_;
  media::VideoWriter video_;
  long matched_ = 0, unmatched_ = 0;
};

}  // namespace camruler::app
