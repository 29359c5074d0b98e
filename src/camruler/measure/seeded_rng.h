// OpenCV's GrabCut and k-means draw from cv::theRNG(), a per-thread generator whose state depends
// on whatever ran before in that thread. SeededRng sets it from the input for one scope and puts
// the caller's state back, so that the same photo gives byte-identical results in any thread.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>

namespace camruler::measure {

class SeededRng {
 public:
  explicit SeededRng(uint64_t seed) : saved_(cv::theRNG().state) { cv::theRNG().state = seed; }
  ~SeededRng() { cv::theRNG().state = saved_; }
  SeededRng(const SeededRng&) = delete;
  SeededRng& operator=(const SeededRng&) = delete;

 private:
  uint64_t saved_;
};

// A seed from the pixels themselves (never zero: OpenCV's generator would stay at zero).
inline uint64_t seed_from_pixels(const cv::Mat& image) {
  const cv::Scalar s = cv::sum(image);
  return 0x9E3779B97F4A7C15ull ^ (uint64_t(s[0]) * 31 + uint64_t(s[1]) * 17 + uint64_t(s[2]) +
                                  uint64_t(image.cols) * 1000003ull + uint64_t(image.rows));
}

}  // namespace camruler::measure
