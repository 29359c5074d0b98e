#include "camruler/measure/sheet_noise.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace camruler::measure {
namespace {

// Noise (grey levels) up to which the edge search works unaided; above it the image is blurred.
constexpr double kCleanNoise = 4.0;
// Blur per grey level of noise above kCleanNoise, and the most blur applied (px at full scale).
constexpr double kSigmaPerLevel = 0.3;
constexpr double kMaxSigma = 4.0;
// Tiles sampled for the estimate: kTilesPerSide^2 squares of kTilePx.
constexpr int kTilesPerSide = 4;
constexpr int kTilePx = 64;

}  // namespace

double luma_noise(const cv::Mat& gray) {
  CV_Assert(gray.type() == CV_8UC1 || gray.type() == CV_32FC1);
  if (gray.empty()) return 0;
  // Tiles on a grid over the photo: the estimate needs some ten thousand pixels, not millions,
  // and tiles spread out see the table and the paper alike.
  std::vector<float> diffs;
  const int tile = std::min({kTilePx, gray.cols, gray.rows});
  for (int i = 0; i < kTilesPerSide; ++i)
    for (int j = 0; j < kTilesPerSide; ++j) {
      const int x = (gray.cols - tile) * (2 * i + 1) / (2 * kTilesPerSide);
      const int y = (gray.rows - tile) * (2 * j + 1) / (2 * kTilesPerSide);
      cv::Mat f, blurred;
      gray(cv::Rect(x, y, tile, tile)).convertTo(f, CV_32F);
      cv::GaussianBlur(f, blurred, cv::Size(0, 0), 2.0);
      for (int r = 0; r < tile; r += 2) {
        const float* a = f.ptr<float>(r);
        const float* b = blurred.ptr<float>(r);
        for (int c = 0; c < tile; c += 2) diffs.push_back(std::abs(a[c] - b[c]));
      }
    }
  std::nth_element(diffs.begin(), diffs.begin() + diffs.size() / 2, diffs.end());
  // Median absolute deviation of a Gaussian: 0.674 sigma (a 2-px blur keeps little of
  // pixel noise, so the difference carries nearly all of it).
  return diffs[diffs.size() / 2] / 0.674;
}

double noise_blur_sigma(double noise, double px_scale) {
  if (!(noise > kCleanNoise)) return 0;
  const double full = std::min(kMaxSigma, kSigmaPerLevel * (noise - kCleanNoise) + 1.0);
  // A downscaled copy has averaged the noise over 1/px_scale pixels per side already.
  return full * std::clamp(px_scale, 0.0, 1.0);
}

cv::Mat smooth_against_noise(const cv::Mat& gray, double noise, double px_scale) {
  const double sigma = noise_blur_sigma(noise, px_scale);
  if (sigma < 0.3) return gray;
  cv::Mat out;
  cv::GaussianBlur(gray, out, cv::Size(0, 0), sigma);
  return out;
}

}  // namespace camruler::measure
