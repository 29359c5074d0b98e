#include "camruler/stereo/stereo_object.h"

#include "camruler/stereo/box_occlusion.h"

namespace camruler::stereo {

std::vector<StereoObject> estimate_objects(const std::vector<LeftObject>& objects,
                                           const std::vector<StereoMatch>& matches,
                                           const DistanceModel& model, DisparityKind disparity) {
  std::vector<StereoObject> out;
  out.reserve(objects.size());
  for (size_t i = 0; i < objects.size() && i < matches.size(); ++i) {
    StereoObject result;
    result.id = objects[i].id;
    result.detection = objects[i].detection;
    result.match = matches[i];
    if (result.match.matched) {
      const cv::Rect2d& box = result.detection.box_in_image;
      result.estimate =
          model.estimate(disparity_of(result.match, disparity), box.width, box.height);
    }
    out.push_back(std::move(result));
  }
  return out;
}

std::vector<StereoObject> measure_objects(const cv::Mat& left_gray, const cv::Mat& right_gray,
                                          const std::vector<LeftObject>& objects,
                                          const DistanceModel& model, const MatchOptions& match,
                                          DisparityKind disparity) {
  std::vector<cv::Rect2d> boxes;
  boxes.reserve(objects.size());
  for (const LeftObject& object : objects) boxes.push_back(object.detection.box_in_image);
  return estimate_objects(objects, match_boxes_in_right(left_gray, right_gray, boxes, match), model,
                          disparity);
}

}  // namespace camruler::stereo
