#include "camruler/measure/paper_illumination.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace camruler::measure {
namespace {

template <typename T>
void cubic_terms(double x, double y, T* out) {
  out[0] = 1;
  out[1] = x;
  out[2] = y;
  out[3] = x * x;
  out[4] = x * y;
  out[5] = y * y;
  out[6] = x * x * x;
  out[7] = x * x * y;
  out[8] = x * y * y;
  out[9] = y * y * y;
}

}  // namespace

std::optional<PaperIllumination> PaperIllumination::fit(const cv::Mat& rectified,
                                                        const cv::Mat& paper_mask, double px_per_mm,
                                                        cv::Point2d origin_px) {
  const int block = std::max(4, int(std::round(8.0 * px_per_mm)));  // 8 mm blocks
  struct Sample {
    double x, y;
    cv::Vec3d value;
  };
  std::vector<Sample> samples;
  std::vector<uchar> channel_values[3];
  for (int by = 0; by + block <= rectified.rows; by += block) {
    for (int bx = 0; bx + block <= rectified.cols; bx += block) {
      for (auto& v : channel_values) v.clear();
      for (int y = by; y < by + block; ++y) {
        const uchar* m = paper_mask.ptr<uchar>(y);
        const cv::Vec3b* p = rectified.ptr<cv::Vec3b>(y);
        for (int x = bx; x < bx + block; ++x)
          if (m[x])
            for (int c = 0; c < 3; ++c) channel_values[c].push_back(p[x][c]);
      }
      if (channel_values[0].size() < size_t(block * block / 2)) continue;
      Sample s;
      s.x = (bx + block / 2.0 - origin_px.x) / px_per_mm;
      s.y = (by + block / 2.0 - origin_px.y) / px_per_mm;
      for (int c = 0; c < 3; ++c) {
        auto& v = channel_values[c];
        auto nth = v.begin() + (v.size() * 9) / 10;  // bright percentile: paper, not objects
        std::nth_element(v.begin(), nth, v.end());
        s.value[c] = *nth;
      }
      samples.push_back(s);
    }
  }
  if (samples.size() < 12) return std::nullopt;
  PaperIllumination model;
  double max_coord = 1;
  for (const auto& s : samples) max_coord = std::max({max_coord, std::abs(s.x), std::abs(s.y)});
  model.scale_mm_ = max_coord;
  const int terms = samples.size() >= 30 ? kTerms : 6;
  std::vector<double> weight(samples.size(), 1.0);
  for (int iteration = 0; iteration < 5; ++iteration) {
    for (int c = 0; c < 3; ++c) {
      cv::Mat A(int(samples.size()), terms, CV_64F), b(int(samples.size()), 1, CV_64F);
      for (size_t i = 0; i < samples.size(); ++i) {
        double t[kTerms];
        cubic_terms(samples[i].x / model.scale_mm_, samples[i].y / model.scale_mm_, t);
        for (int k = 0; k < terms; ++k) A.at<double>(int(i), k) = t[k] * weight[i];
        b.at<double>(int(i)) = samples[i].value[c] * weight[i];
      }
      cv::Mat coef;
      cv::solve(A, b, coef, cv::DECOMP_SVD);
      model.coefficients_[c].fill(0);
      for (int k = 0; k < terms; ++k) model.coefficients_[c][k] = coef.at<double>(k);
    }
    // Blocks well below the surface are covered by objects or shadows: drop them.
    for (size_t i = 0; i < samples.size(); ++i) {
      const cv::Vec3d fit = model.at({samples[i].x, samples[i].y});
      const double ratio = (samples[i].value[0] + samples[i].value[1] + samples[i].value[2]) /
                           std::max(1.0, fit[0] + fit[1] + fit[2]);
      weight[i] = ratio < 0.93 ? 0.0 : 1.0;
    }
  }
  return model;
}

cv::Vec3d PaperIllumination::at(const cv::Point2d& p) const {
  double t[kTerms];
  cubic_terms(p.x / scale_mm_, p.y / scale_mm_, t);
  cv::Vec3d out;
  for (int c = 0; c < 3; ++c) {
    double v = 0;
    for (int k = 0; k < kTerms; ++k) v += coefficients_[c][k] * t[k];
    out[c] = std::max(v, 1.0);
  }
  return out;
}

cv::Mat PaperIllumination::render(cv::Size size, double px_per_mm, cv::Point2d origin_mm) const {
  // The surface is smooth: evaluate on a coarse grid and interpolate.
  const int step = 8;
  const cv::Size coarse((size.width + step - 1) / step + 1, (size.height + step - 1) / step + 1);
  cv::Mat grid(coarse, CV_32FC3);
  for (int v = 0; v < coarse.height; ++v)
    for (int u = 0; u < coarse.width; ++u) {
      const cv::Vec3d c = at(origin_mm + cv::Point2d(u * step, v * step) / px_per_mm);
      grid.at<cv::Vec3f>(v, u) = cv::Vec3f(float(c[0]), float(c[1]), float(c[2]));
    }
  cv::Mat out;
  cv::resize(grid, out, cv::Size(coarse.width * step, coarse.height * step), 0, 0,
             cv::INTER_LINEAR);
  return out(cv::Rect(0, 0, size.width, size.height)).clone();
}

namespace {

// `formula(pixel, paper)` for every pixel, in parallel, into a CV_32F image.
template <typename Formula>
cv::Mat per_pixel(const cv::Mat& bgr_u8, const cv::Mat& paper, Formula formula) {
  cv::Mat out(bgr_u8.size(), CV_32F);
  cv::parallel_for_(cv::Range(0, bgr_u8.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      const cv::Vec3b* p = bgr_u8.ptr<cv::Vec3b>(y);
      const cv::Vec3f* q = paper.ptr<cv::Vec3f>(y);
      float* o = out.ptr<float>(y);
      for (int x = 0; x < bgr_u8.cols; ++x) o[x] = formula(p[x], q[x]);
    }
  });
  return out;
}

// Per-channel ratio to paper, their luma-weighted mean, and the largest channel's departure.
struct Ratios {
  float luma, chroma;
};

Ratios ratios(const cv::Vec3b& p, const cv::Vec3f& q) {
  const float rb = p[0] / q[0], rg = p[1] / q[1], rr = p[2] / q[2];
  const float luma = 0.114f * rb + 0.587f * rg + 0.299f * rr;
  return {luma, std::max({std::abs(rb - luma), std::abs(rg - luma), std::abs(rr - luma)})};
}

}  // namespace

cv::Mat paper_difference(const cv::Mat& bgr_u8, const cv::Mat& paper) {
  return per_pixel(bgr_u8, paper, [](const cv::Vec3b& p, const cv::Vec3f& q) {
    const Ratios r = ratios(p, q);
    return std::max(1.0f - r.luma, r.chroma);
  });
}

cv::Mat paper_chroma_difference(const cv::Mat& bgr_u8, const cv::Mat& paper) {
  return per_pixel(bgr_u8, paper, [](const cv::Vec3b& p, const cv::Vec3f& q) {
    const Ratios r = ratios(p, q);
    return r.chroma / std::max(r.luma, 0.05f);
  });
}

cv::Mat paper_luma_difference(const cv::Mat& bgr_u8, const cv::Mat& paper) {
  return per_pixel(bgr_u8, paper, [](const cv::Vec3b& p, const cv::Vec3f& q) {
    const float luma = 0.114f * p[0] + 0.587f * p[1] + 0.299f * p[2];
    const float paper_luma = 0.114f * q[0] + 0.587f * q[1] + 0.299f * q[2];
    return 1.0f - luma / paper_luma;
  });
}

}  // namespace camruler::measure
