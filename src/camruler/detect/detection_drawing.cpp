#include "camruler/detect/detection_drawing.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace camruler::detect {

cv::Mat draw_detections(const cv::Mat& bgr, const std::vector<Detection>& detections) {
  cv::Mat out = bgr.clone();
  const int thickness = std::max(1, int(std::lround(std::max(out.cols, out.rows) / 400.0)));
  for (const Detection& d : detections) {
    const cv::Scalar color((d.class_id * 67) % 256, (d.class_id * 151 + 80) % 256,
                           (d.class_id * 37 + 160) % 256);
    cv::rectangle(out, cv::Rect(d.box_in_image), color, thickness);
    std::ostringstream label;
    label << d.class_name << " " << std::fixed << std::setprecision(2) << d.score;
    cv::putText(out, label.str(),
                cv::Point(int(d.box_in_image.x), std::max(12, int(d.box_in_image.y) - 4)),
                cv::FONT_HERSHEY_SIMPLEX, 0.5 * thickness, color, thickness);
  }
  return out;
}

}  // namespace camruler::detect
