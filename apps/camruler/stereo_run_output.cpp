#include "stereo_run_output.h"

#include "stereo_common.h"

#include <opencv2/imgproc.hpp>

#include <cmath>

namespace camruler::app {

namespace {

double rounded(double value, double scale) {
  return std::round(value * scale) / scale;
}

nlohmann::json box_json(const cv::Rect2d& b) {
  return {rounded(b.x, 100), rounded(b.y, 100), rounded(b.width, 100), rounded(b.height, 100)};
}

// The 3D box fitted to the object's points (docs/STEREO.md, box3d), or why there is none.
nlohmann::json box3d_json(const stereo::ObjectExtent& e) {
  nlohmann::json j;
  j["points"] = e.points;
  if (!e.box) {
    j["reason"] = e.reason;
    return j;
  }
  const stereo::FittedBox3d& b = *e.box;
  j["center_mm"] = {rounded(b.center_mm[0], 10), rounded(b.center_mm[1], 10),
                    rounded(b.center_mm[2], 10)};
  j["yaw_deg"] = rounded(b.yaw_deg, 10);
  j["width_mm"] = rounded(b.width_mm, 10);
  j["height_mm"] = rounded(b.height_mm, 10);
  j["depth_mm"] = rounded(b.depth_mm, 10);
  j["depth_observed"] = b.depth_observed;
  j["height_from_ground"] = b.height_from_ground;
  j["up"] = {rounded(b.up[0], 1000), rounded(b.up[1], 1000), rounded(b.up[2], 1000)};
  if (e.surface_distance_mm) j["surface_distance_mm"] = rounded(*e.surface_distance_mm, 10);
  return j;
}

nlohmann::json object_json(const stereo::StereoObject& obj) {
  nlohmann::json j;
  j["id"] = obj.id;
  j["class"] = obj.detection.class_name.empty() ? std::to_string(obj.detection.class_id)
                                                : obj.detection.class_name;
  j["score"] = rounded(double(obj.detection.score), 1000);
  j["box_left"] = box_json(obj.detection.box_in_image);
  const stereo::StereoMatch& m = obj.match;
  j["matched"] = m.matched;
  j["match_score"] = rounded(m.score, 1000);
  if (!m.matched) {
    j["reason"] = m.reason;
    return j;
  }
  j["matched_by"] = m.matched_by;
  j["box_right"] = box_json(m.box_in_right);
  j["disparity_px"] = rounded(m.disparity_px, 1000);
  j["disparity_paper_px"] = m.disparity_paper_px;
  if (!obj.estimate) {
    j["reason"] = "the model has no distance for this disparity";
    return j;
  }
  j["distance_mm"] = rounded(obj.estimate->distance_mm, 10);
  j["width_mm"] = rounded(obj.estimate->width_mm, 10);
  j["height_mm"] = rounded(obj.estimate->height_mm, 10);
  if (obj.extent) j["box3d"] = box3d_json(*obj.extent);
  if (obj.smoothed) {
    j["distance_smoothed_mm"] = rounded(obj.smoothed->distance_mm, 10);
    j["width_smoothed_mm"] = rounded(obj.smoothed->width_mm, 10);
    j["height_smoothed_mm"] = rounded(obj.smoothed->height_mm, 10);
  }
  return j;
}

std::string label(const stereo::StereoObject& obj) {
  // Appended piece by piece: g++ 12 warns (-Wrestrict, a false positive) on the chained form.
  std::string text = "#";
  text += std::to_string(obj.id);
  if (!obj.match.matched) return text.append(" unmatched");
  if (const auto& e = obj.estimate) {
    for (const std::string& piece :
         {std::string(" "), fixed(e->distance_mm / 10, 0), std::string("cm "),
          fixed(e->width_mm / 10, 0), std::string("x"), fixed(e->height_mm / 10, 0)})
      text += piece;
  }
  return text;
}

// The fitted 3D box's edges: bottom and top faces and the four uprights.
void draw_box3d(cv::Mat& canvas, const std::vector<cv::Point2d>& corners) {
  if (corners.size() != 8) return;
  const cv::Scalar color(255, 160, 0);
  for (int k = 0; k < 4; ++k) {
    for (int face : {0, 4})
      cv::line(canvas, corners[size_t(face + k)], corners[size_t(face + (k + 1) % 4)], color, 1,
               cv::LINE_AA);
    cv::line(canvas, corners[size_t(k)], corners[size_t(k + 4)], color, 1, cv::LINE_AA);
  }
}

}  // namespace

nlohmann::json stereo_frame_json(const stereo::StereoFrame& frame) {
  nlohmann::json line;
  line["frame"] = frame.frame;
  line["objects"] = nlohmann::json::array();
  for (const stereo::StereoObject& obj : frame.objects) line["objects"].push_back(object_json(obj));
  return line;
}

nlohmann::json stereo_summary_json(long frames, double wall_ms, long objects_matched,
                                   long objects_unmatched, const stereo::StereoStageTimes& total,
                                   double capture_ms) {
  nlohmann::json summary;
  summary["frames"] = frames;
  summary["fps"] = frames > 0 ? rounded(frames / (wall_ms / 1000), 10) : 0;
  summary["objects_matched"] = objects_matched;
  summary["objects_unmatched"] = objects_unmatched;
  const std::pair<const char*, double> stages[] = {
      {"capture", capture_ms},   {"rectify", total.rectify_ms}, {"detect", total.detect_ms},
      {"track", total.track_ms}, {"match", total.match_ms},     {"model", total.model_ms},
      {"box3d", total.extent_ms}};
  for (const auto& [stage, ms] : stages)
    summary["latency_ms"][stage] = frames ? rounded(ms / double(frames), 100) : 0;
  return nlohmann::json{{"summary", summary}};
}

cv::Mat annotated_left(const stereo::StereoFrame& frame) {
  cv::Mat canvas = frame.left.clone();
  for (const stereo::StereoObject& obj : frame.objects) {
    const cv::Scalar color = obj.match.matched ? cv::Scalar(0, 200, 0) : cv::Scalar(0, 0, 230);
    const cv::Rect2d& box = obj.detection.box_in_image;
    cv::rectangle(canvas, box, color, 2);
    if (obj.extent) draw_box3d(canvas, obj.extent->corners_px);
    const cv::Point at(int(box.x), std::max(12, int(box.y) - 4));
    cv::putText(canvas, label(obj), at, cv::FONT_HERSHEY_SIMPLEX, 0.5, color, 1, cv::LINE_AA);
  }
  return canvas;
}

std::string StereoRunSinks::write(const stereo::StereoFrame& frame) {
  for (const stereo::StereoObject& obj : frame.objects)
    ++(obj.match.matched ? matched_ : unmatched_);
  out_ << stereo_frame_json(frame).dump() << "\n";
  if (video_path_.empty()) return {};
  if (!video_.isOpened()) {
    video_.open(video_path_, media::VideoWriter::fourcc('m', 'p', '4', 'v'), 30, frame.left.size());
    if (!video_.isOpened()) return "cannot write the video " + video_path_;
  }
  video_.write(annotated_left(frame));
  return {};
}

void StereoRunSinks::write_summary(const stereo::StereoPipeline& pipeline, double wall_ms,
                                   double capture_ms) {
  out_ << stereo_summary_json(pipeline.frames_measured(), wall_ms, matched_, unmatched_,
                              pipeline.total_times(), capture_ms)
              .dump()
       << "\n";
}

}  // namespace camruler::app
