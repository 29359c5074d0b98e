#include "camruler/synth/scene_draw.h"

#include <algorithm>

namespace camruler::synth {
namespace {

Poly decimate(const Poly& p) {
  if (p.size() <= 96) return p;
  Poly out;
  const size_t step = p.size() / 90;
  for (size_t i = 0; i < p.size(); i += step) out.push_back(p[i]);
  return out;
}

}  // namespace

Poly ellipse_outline(double a, double b, int n) {
  Poly p;
  p.reserve(n);
  for (int i = 0; i < n; ++i) {
    const double t = 2 * CV_PI * i / n;
    p.emplace_back(a * std::cos(t), b * std::sin(t));
  }
  return p;
}

Poly transform(const Poly& p, double angle, const cv::Point2d& center) {
  const double c = std::cos(angle), s = std::sin(angle);
  Poly out;
  out.reserve(p.size());
  for (const auto& q : p)
    out.emplace_back(center.x + c * q.x - s * q.y, center.y + s * q.x + c * q.y);
  return out;
}

double separation(const Poly& a_full, const Poly& b_full) {
  const Poly a = decimate(a_full), b = decimate(b_full);
  double best = -1e18;
  for (const Poly* src : {&a, &b}) {
    for (size_t i = 0; i < src->size(); ++i) {
      const cv::Point2d e = (*src)[(i + 1) % src->size()] - (*src)[i];
      const double len = cv::norm(e);
      if (len < 1e-9) continue;
      const cv::Point2d n(-e.y / len, e.x / len);
      double amin = 1e18, amax = -1e18, bmin = 1e18, bmax = -1e18;
      for (const auto& q : a) {
        const double d = n.dot(q);
        amin = std::min(amin, d);
        amax = std::max(amax, d);
      }
      for (const auto& q : b) {
        const double d = n.dot(q);
        bmin = std::min(bmin, d);
        bmax = std::max(bmax, d);
      }
      best = std::max(best, std::max(bmin - amax, amin - bmax));
    }
  }
  return best;
}

cv::Vec3d hsv_to_bgr(double h, double s, double v) {
  const double c = v * s, hp = std::fmod(h, 360.0) / 60.0;
  const double x = c * (1 - std::abs(std::fmod(hp, 2.0) - 1));
  double r = 0, g = 0, b = 0;
  if (hp < 1)
    r = c, g = x;
  else if (hp < 2)
    r = x, g = c;
  else if (hp < 3)
    g = c, b = x;
  else if (hp < 4)
    g = x, b = c;
  else if (hp < 5)
    r = x, b = c;
  else
    r = c, b = x;
  const double m = v - c;
  return cv::Vec3d(b + m, g + m, r + m) * 255.0;
}

cv::Vec3d object_colour(Draw& draw) {
  for (;;) {
    cv::Vec3d bgr = draw.chance(0.2) ? cv::Vec3d(1, 1, 1) * draw.uniform(15, 70)
                                     : hsv_to_bgr(draw.uniform(0, 360), draw.uniform(0.55, 1.0),
                                                  draw.uniform(0.2, 0.75));
    const double luma = 0.114 * bgr[0] + 0.587 * bgr[1] + 0.299 * bgr[2];
    if (luma <= 150) return bgr;
  }
}

}  // namespace camruler::synth
