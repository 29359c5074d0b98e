#include "camruler/detect/yolo_head.h"

#include <algorithm>
#include <cmath>

namespace camruler::detect {
namespace {

float sigmoid(float x) {
  return 1.0f / (1.0f + std::exp(-x));
}

// Expected bin of a DFL distribution: sum_i i * softmax(logits)_i, with logits strided by step.
// reg_max 1 means no DFL (Ultralytics uses nn.Identity): the value is the distance itself.
float dfl_expectation(const float* logits, int reg_max, std::size_t step) {
  if (reg_max == 1) return logits[0];
  float peak = logits[0];
  for (int i = 1; i < reg_max; ++i) peak = std::max(peak, logits[i * step]);
  float sum = 0, weighted = 0;
  for (int i = 0; i < reg_max; ++i) {
    const float e = std::exp(logits[i * step] - peak);
    sum += e;
    weighted += e * float(i);
  }
  return weighted / sum;
}

}  // namespace

std::vector<Candidate> decode_head(const std::vector<HeadLevel>& levels, int num_classes,
                                   int reg_max, const std::vector<float>& class_thresholds) {
  std::vector<Candidate> out;
  std::vector<float> best_logit;
  std::vector<int> best_class;
  for (const HeadLevel& level : levels) {
    const std::size_t plane = std::size_t(level.height) * level.width;
    const float* cls = level.data + std::size_t(4 * reg_max) * plane;
    // Best class per cell, scanning each class plane contiguously.
    best_logit.assign(cls, cls + plane);
    best_class.assign(plane, 0);
    for (int c = 1; c < num_classes; ++c) {
      const float* p = cls + std::size_t(c) * plane;
      for (std::size_t a = 0; a < plane; ++a) {
        if (p[a] > best_logit[a]) {
          best_logit[a] = p[a];
          best_class[a] = c;
        }
      }
    }
    for (std::size_t a = 0; a < plane; ++a) {
      const float score = sigmoid(best_logit[a]);
      if (!(score > class_thresholds[best_class[a]])) continue;
      const int x = int(a % level.width), y = int(a / level.width);
      float dist[4];
      for (int k = 0; k < 4; ++k) {
        dist[k] =
            dfl_expectation(level.data + std::size_t(k * reg_max) * plane + a, reg_max, plane);
      }
      const float ax = x + 0.5f, ay = y + 0.5f, s = float(level.stride);
      const float x1 = (ax - dist[0]) * s, y1 = (ay - dist[1]) * s;
      const float x2 = (ax + dist[2]) * s, y2 = (ay + dist[3]) * s;
      out.push_back({cv::Rect2d(x1, y1, x2 - x1, y2 - y1), score, best_class[a]});
    }
  }
  return out;
}

std::vector<Candidate> decode_output(const float* data, int num_anchors, int num_classes,
                                     const std::vector<float>& class_thresholds) {
  std::vector<Candidate> out;
  const std::size_t n = std::size_t(num_anchors);
  for (std::size_t a = 0; a < n; ++a) {
    int best = 0;
    float score = data[4 * n + a];
    for (int c = 1; c < num_classes; ++c) {
      const float v = data[(4 + c) * n + a];
      if (v > score) {
        score = v;
        best = c;
      }
    }
    if (!(score > class_thresholds[best])) continue;
    const float cx = data[a], cy = data[n + a], w = data[2 * n + a], h = data[3 * n + a];
    out.push_back({cv::Rect2d(cx - w / 2, cy - h / 2, w, h), score, best});
  }
  return out;
}

}  // namespace camruler::detect
