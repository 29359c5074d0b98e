#include "camruler/stereo/box_disparity.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace camruler::stereo {

RegionDisparity region_disparity(const cv::Mat& left_gray, const cv::Mat& right_gray,
                                 const cv::Rect& region, double min_disparity_px,
                                 double max_disparity_px, const RegionDisparityOptions& options) {
  RegionDisparity out;
  const cv::Rect image(0, 0, left_gray.cols, left_gray.rows);
  const cv::Rect box = region & image;
  if (box.area() <= 0 || right_gray.size() != left_gray.size() ||
      max_disparity_px < min_disparity_px || min_disparity_px < 0)
    return out;
  int scale = 1;
  while (std::max(box.width, box.height) > options.max_side_px * scale && scale < 4) scale *= 2;
  // SGBM's disparity range at the reduced scale, a multiple of 16 as it requires.
  const int dmin = int(std::floor(min_disparity_px / scale));
  const int span = int(std::ceil(max_disparity_px / scale)) - dmin + 1;
  const int num = std::max(16, (span + 15) / 16 * 16);
  // The crop starts far enough left for the whole range, plus SGBM's block half-width.
  const int reach = (dmin + num) * scale + options.block_size * scale;
  const int x0 = std::max(0, box.x - reach);
  const cv::Rect crop(x0, box.y, box.x + box.width - x0, box.height);
  cv::Mat l = left_gray(crop), r = right_gray(crop);
  if (scale > 1) {
    cv::resize(l, l, cv::Size(crop.width / scale, crop.height / scale), 0, 0, cv::INTER_AREA);
    cv::resize(r, r, l.size(), 0, 0, cv::INTER_AREA);
  }
  const int off = (box.x - x0) / scale;  // first column of the box in the reduced crop
  const int cols = std::min(l.cols - off, box.width / scale), rows = l.rows;
  if (cols <= 0 || rows <= options.block_size) return out;
  const int bs = options.block_size;
  auto sgbm = cv::StereoSGBM::create(dmin, num, bs, 8 * bs * bs, 32 * bs * bs, 1, 0,
                                     options.uniqueness_ratio, options.speckle_window, 2);
  cv::Mat disparity;
  sgbm->compute(l, r, disparity);
  out.region = cv::Rect(box.x, box.y, cols * scale, rows * scale);
  out.scale = scale;
  out.raw = disparity(cv::Rect(off, 0, cols, rows)).clone();
  out.invalid_below = int16_t(dmin * 16);
  // Cells whose whole range does not fit in the crop's left part are undecided, not matched.
  const int first_valid = dmin + num - 1 - off;
  if (first_valid > 0)
    out.raw.colRange(0, std::min(cols, first_valid)).setTo(int16_t(dmin * 16 - 16));
  return out;
}

}  // namespace camruler::stereo
