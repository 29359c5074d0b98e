#include "camruler/stereo/stereo_measurer.h"

#include "camruler/stereo/box_occlusion.h"

namespace camruler::stereo {

std::vector<StereoObject> measure_objects(const cv::Mat& left_gray, const cv::Mat& right_gray,
                                          const std::vector<LeftObject>& objects,
                                          const DistanceModel& model,
                                          const StereoMeasureOptions& options) {
  std::vector<cv::Rect2d> boxes;
  for (const LeftObject& object : objects) boxes.push_back(object.detection.box_in_image);
  const std::vector<StereoMatch> matches =
      match_boxes_in_right(left_gray, right_gray, boxes, options.match);
  std::vector<StereoObject> out;
  out.reserve(objects.size());
  for (size_t i = 0; i < objects.size(); ++i) {
    const LeftObject& object = objects[i];
    StereoObject result;
    result.id = object.id;
    result.detection = object.detection;
    result.match = matches[i];
    if (result.match.matched) {
      const double d = options.disparity == DisparityKind::kPaper ? result.match.disparity_paper_px
                                                                  : result.match.disparity_px;
      result.estimate = model.estimate(d, object.detection.box_in_image.width,
                                       object.detection.box_in_image.height);
    }
    out.push_back(std::move(result));
  }
  return out;
}

}  // namespace camruler::stereo
