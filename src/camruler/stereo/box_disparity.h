// Dense disparity over one region of a rectified pair (OpenCV's StereoSGBM), searched only over
// the disparities an object can have there: the region is cropped from both images (the right
// crop reaches max_disparity further left), reduced by 2 or 4 when large so that the cost stays
// bounded by the region's size cap, not by the image, and matched with SGBM's left-right and
// uniqueness checks. Pixels SGBM cannot decide (no texture, occluded in the right image) are
// invalid, never guessed.
//
//   RegionDisparity d = region_disparity(left_gray, right_gray, region, 20, 90);
//   for each valid (row, col): u = d.column_x(col), v = d.row_y(row), disparity = d.at(row, col)
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>

namespace camruler::stereo {

struct RegionDisparityOptions {
  int max_side_px = 256;  // the region is reduced until its longer side is at most this
  int block_size = 3;     // SGBM's matched block, at the reduced scale
  int uniqueness_ratio = 10;
  int speckle_window = 40;  // small islands of disparity (reduced pixels) are invalidated
};

struct RegionDisparity {
  cv::Rect region;  // in the full-resolution left image (clipped to it)
  int scale = 1;    // full-resolution pixels per pixel of `raw`
  cv::Mat raw;      // CV_16S, SGBM's fixed point (1/16 px at the reduced scale); invalid < min
  int16_t invalid_below = 0;  // raw values below this are invalid
  bool empty() const { return raw.empty(); }
  bool valid(int row, int col) const { return raw.at<int16_t>(row, col) >= invalid_below; }
  // Disparity in full-resolution pixels.
  double at(int row, int col) const { return raw.at<int16_t>(row, col) * scale / 16.0; }
  // The full-resolution pixel-centre coordinates (OpenCV's convention) of a cell of `raw`.
  double column_x(int col) const { return region.x + col * scale + 0.5 * (scale - 1); }
  double row_y(int row) const { return region.y + row * scale + 0.5 * (scale - 1); }
};

// left_gray, right_gray: CV_8UC1 of one size; disparities x_left - x_right searched over
// [min_disparity_px, max_disparity_px] (full-resolution pixels). Empty when the region lies
// outside the image or the range is empty.
RegionDisparity region_disparity(const cv::Mat& left_gray, const cv::Mat& right_gray,
                                 const cv::Rect& region, double min_disparity_px,
                                 double max_disparity_px,
                                 const RegionDisparityOptions& options = {});

}  // namespace camruler::stereo
