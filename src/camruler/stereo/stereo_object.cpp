#include "camruler/stereo/stereo_object.h"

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

}  // namespace camruler::stereo
