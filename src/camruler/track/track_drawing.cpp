#include "camruler/track/track_drawing.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <string>

namespace camruler::track {

cv::Scalar track_color(int id) {
  return cv::Scalar((id * 67 + 40) % 256, (id * 151 + 80) % 256, (id * 37 + 160) % 256);
}

void draw_tracks(cv::Mat& frame, const std::vector<TrackedObject>& objects) {
  for (const TrackedObject& o : objects) {
    const cv::Scalar color = track_color(o.track_id);
    cv::rectangle(frame, cv::Rect(o.box_in_image), color, 2);
    std::string label = "#";
    label += std::to_string(o.track_id);
    if (!o.class_name.empty()) label += " " + o.class_name;
    cv::putText(frame, label,
                cv::Point(int(o.box_in_image.x), std::max(12, int(o.box_in_image.y) - 4)),
                cv::FONT_HERSHEY_SIMPLEX, 0.5, color, 1, cv::LINE_AA);
  }
}

}  // namespace camruler::track
