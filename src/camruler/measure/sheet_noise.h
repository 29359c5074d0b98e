// Pixel noise of a photo and the smoothing that keeps it from making edges: in dim light a phone
// raises its gain, and the grain (a dozen grey levels per pixel) is then as strong as the step
// between paper and table. A symmetric blur does not move a straight edge, so the sheet's sides
// are located as well on the smoothed image as on a clean one.
//
//   const double noise = luma_noise(gray_u8);           // grey levels, ~1 on a clean photo
//   cv::Mat smooth = smooth_against_noise(gray_f32, noise, 1.0);
#pragma once

#include <opencv2/core.hpp>

namespace camruler::measure {

// Robust estimate of the luma noise, grey levels: the median absolute difference between the
// image and its 2-px blur, over a subsample of pixels, scaled to a standard deviation. Table
// texture counts too (it makes edges as noise does). `gray`: CV_8UC1 or CV_32FC1.
double luma_noise(const cv::Mat& gray);

// The blur (Gaussian sigma, px) that brings noise of `noise` grey levels at `px_scale` (1: the
// image the noise was measured on; 1/3: a copy downscaled three times, whose noise is lower) to
// a level where edge steps of paper on a table stand out. 0 for clean photos.
double noise_blur_sigma(double noise, double px_scale);

// `gray` blurred by noise_blur_sigma (`gray` itself, sharing its pixels, when none is needed).
cv::Mat smooth_against_noise(const cv::Mat& gray, double noise, double px_scale);

}  // namespace camruler::measure
