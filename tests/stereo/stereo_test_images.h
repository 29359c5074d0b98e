// Generated images for the stereo tests: seeded smooth texture, and the right view of a
// fronto-parallel plane (the left image moved left by the disparity, bicubic).
#pragma once

#include <opencv2/imgproc.hpp>

#include <cstdint>

namespace camruler::stereo::test_images {

// Blurred uniform noise spanning [lo, hi] grey levels.
inline cv::Mat texture(cv::Size size, uint64_t seed, double lo = 20, double hi = 235,
                       double blur = 2.0) {
  cv::RNG rng(seed);
  cv::Mat noise(size, CV_32F);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), blur);
  cv::normalize(noise, noise, lo, hi, cv::NORM_MINMAX);
  cv::Mat out;
  noise.convertTo(out, CV_8U);
  return out;
}

inline cv::Mat shifted(const cv::Mat& image, double shift) {
  cv::Mat out;
  cv::warpAffine(image, out, cv::Matx23d(1, 0, -shift, 0, 1, 0), image.size(), cv::INTER_CUBIC,
                 cv::BORDER_REFLECT);
  return out;
}

}  // namespace camruler::stereo::test_images
