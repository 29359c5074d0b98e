#include "camruler/detect/prototype_masks.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace camruler::detect {
namespace {

// First index r of [0, n) with r >= v (crop_mask keeps r >= x1 and r < x2).
int first_at_or_above(double v, int n) {
  return std::clamp(int(std::ceil(v)), 0, n);
}

// cv::resize's INTER_LINEAR source position for destination index d: (d + 0.5) * scale - 0.5,
// computed in float as OpenCV does, clamped to the first/last source pixel at the borders.
struct Tap {
  int lo = 0, hi = 0;
  float w = 0;  // weight of hi
};
std::vector<Tap> linear_taps(int src_n, int dst_n, int from, int to) {
  const double scale = double(src_n) / dst_n;
  std::vector<Tap> taps;
  taps.reserve(std::size_t(std::max(0, to - from)));
  for (int d = from; d < to; ++d) {
    float f = float((d + 0.5) * scale - 0.5);
    int s = int(std::floor(f));
    f -= float(s);
    if (s < 0) s = 0, f = 0;
    if (s >= src_n - 1) s = src_n - 1, f = 0;
    taps.push_back({s, std::min(s + 1, src_n - 1), f});
  }
  return taps;
}

// `roi` of cv::resize(full, dst_size) where `part` is the region of `full` (of size full_size)
// starting at `origin`; part must hold every source pixel the roi samples.
cv::Mat resample(const cv::Mat& part, cv::Point origin, cv::Size full_size, cv::Size dst_size,
                 const cv::Rect& roi) {
  const auto xs = linear_taps(full_size.width, dst_size.width, roi.x, roi.x + roi.width);
  const auto ys = linear_taps(full_size.height, dst_size.height, roi.y, roi.y + roi.height);
  CV_Assert(xs.front().lo >= origin.x && xs.back().hi < origin.x + part.cols);
  CV_Assert(ys.front().lo >= origin.y && ys.back().hi < origin.y + part.rows);
  // Horizontal pass over the source rows the roi needs, then vertical, as cv::resize does.
  const int row0 = ys.front().lo, row1 = ys.back().hi;
  cv::Mat across(row1 - row0 + 1, roi.width, CV_32F);
  for (int r = row0; r <= row1; ++r) {
    const float* s = part.ptr<float>(r - origin.y) - origin.x;
    float* d = across.ptr<float>(r - row0);
    for (int x = 0; x < roi.width; ++x) {
      const Tap& t = xs[std::size_t(x)];
      d[x] = s[t.lo] * (1 - t.w) + s[t.hi] * t.w;
    }
  }
  cv::Mat out(roi.size(), CV_32F);
  for (int y = 0; y < roi.height; ++y) {
    const Tap& t = ys[std::size_t(y)];
    const float* a = across.ptr<float>(t.lo - row0);
    const float* b = across.ptr<float>(t.hi - row0);
    float* d = out.ptr<float>(y);
    for (int x = 0; x < roi.width; ++x) d[x] = a[x] * (1 - t.w) + b[x] * t.w;
  }
  return out;
}

// The source pixels [first, last] that destination indices [from, to) sample.
std::pair<int, int> source_span(int src_n, int dst_n, int from, int to) {
  const auto taps = linear_taps(src_n, dst_n, from, to);
  return {taps.front().lo, taps.back().hi};
}

}  // namespace

cv::Mat mask_probability_in_prototypes(const PrototypeTensor& protos, const float* coeffs,
                                       const cv::Rect2d& box, cv::Size input_size) {
  const int mh = protos.height, mw = protos.width;
  cv::Mat prob = cv::Mat::zeros(mh, mw, CV_32F);
  if (!protos.data || mh <= 0 || mw <= 0 || input_size.area() <= 0) return prob;
  const double sx = double(mw) / input_size.width, sy = double(mh) / input_size.height;
  const int c0 = first_at_or_above(box.x * sx, mw);
  const int c1 = first_at_or_above((box.x + box.width) * sx, mw);
  const int r0 = first_at_or_above(box.y * sy, mh);
  const int r1 = first_at_or_above((box.y + box.height) * sy, mh);
  if (c1 <= c0 || r1 <= r0) return prob;
  // Only the crop is computed: crop_mask zeroes the rest after the sigmoid anyway.
  const cv::Rect crop(c0, r0, c1 - c0, r1 - r0);
  cv::Mat logits = cv::Mat::zeros(crop.size(), CV_32F);
  const std::size_t plane = std::size_t(mh) * mw;
  for (int k = 0; k < protos.channels; ++k) {
    const cv::Mat proto(mh, mw, CV_32F, const_cast<float*>(protos.data + k * plane));
    cv::scaleAdd(proto(crop), coeffs[k], logits, logits);
  }
  cv::exp(-logits, logits);
  cv::Mat p = prob(crop);
  cv::divide(1.0, 1.0 + logits, p);
  return prob;
}

cv::Mat mask_probability_in_input(const PrototypeTensor& protos, const float* coeffs,
                                  const cv::Rect2d& box_in_input, cv::Size input_size) {
  const cv::Mat prob = mask_probability_in_prototypes(protos, coeffs, box_in_input, input_size);
  cv::Mat up;
  cv::resize(prob, up, input_size, 0, 0, cv::INTER_LINEAR);
  return up;
}

cv::Mat resize_linear_roi(const cv::Mat& src, cv::Size dst_size, const cv::Rect& roi) {
  CV_Assert(src.type() == CV_32F && !src.empty() && !roi.empty());
  CV_Assert((roi & cv::Rect(cv::Point(0, 0), dst_size)) == roi);
  return resample(src, {0, 0}, src.size(), dst_size, roi);
}

InstanceMask instance_mask_in_image(const PrototypeTensor& protos, const float* coeffs,
                                    const cv::Rect2d& box_in_input, const Letterbox& lb) {
  InstanceMask out;
  const cv::Rect image_rect(cv::Point(0, 0), lb.image_size);
  const cv::Rect unpadded = cv::Rect(lb.left, lb.top, lb.scaled_size.width, lb.scaled_size.height) &
                            cv::Rect(cv::Point(0, 0), lb.input_size);
  if (image_rect.empty() || unpadded.empty() || protos.width <= 0 || lb.gain <= 0) return out;
  // The mask can pass its box by less than one prototype pixel (bilinear upsampling).
  const double margin = double(lb.input_size.width) / protos.width / lb.gain + 1;
  const cv::Rect2d box = image_from_input(box_in_input, lb);
  const cv::Point tl(int(std::floor(box.x - margin)), int(std::floor(box.y - margin)));
  const cv::Point br(int(std::ceil(box.br().x + margin)), int(std::ceil(box.br().y + margin)));
  out.roi_in_image = cv::Rect(tl, br) & image_rect;
  if (out.roi_in_image.empty()) return out;
  // Only the input pixels that the roi samples are upsampled (step 3), then resampled to the
  // image (step 4): the same values as the two whole-image resizes, at a fraction of the memory.
  const cv::Rect& r = out.roi_in_image;
  const auto [x0, x1] = source_span(unpadded.width, lb.image_size.width, r.x, r.x + r.width);
  const auto [y0, y1] = source_span(unpadded.height, lb.image_size.height, r.y, r.y + r.height);
  const cv::Rect in_input(unpadded.x + x0, unpadded.y + y0, x1 - x0 + 1, y1 - y0 + 1);
  const cv::Mat prob = mask_probability_in_prototypes(protos, coeffs, box_in_input, lb.input_size);
  const cv::Mat part = resample(prob, {0, 0}, prob.size(), lb.input_size, in_input);
  out.mask = resample(part, {x0, y0}, unpadded.size(), lb.image_size, r) > 0.5f;
  return out;
}

cv::Mat full_mask(const InstanceMask& mask, cv::Size image_size) {
  cv::Mat full = cv::Mat::zeros(image_size, CV_8U);
  const cv::Rect roi = mask.roi_in_image & cv::Rect(cv::Point(0, 0), image_size);
  if (!mask.mask.empty() && roi == mask.roi_in_image) mask.mask.copyTo(full(roi));
  return full;
}

}  // namespace camruler::detect
