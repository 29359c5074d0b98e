#include "camruler/stereo/stereo_measurer.h"

namespace camruler::stereo {

std::vector<StereoObject> measure_objects(const cv::Mat& left_gray, const cv::Mat& right_gray,
                                          const std::vector<LeftObject>& objects,
                                          const DistanceModel& model,
                                          const StereoMeasureOptions& options) {
  std::vector<StereoObject> out;
  out.reserve(objects.size());
  for (const LeftObject& object : objects) {
    StereoObject result;
    result.id = object.id;
    result.detection = object.detection;
    result.match =
        match_in_right(left_gray, right_gray, object.detection.box_in_image, options.match);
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
