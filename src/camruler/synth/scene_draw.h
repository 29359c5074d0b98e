// Drawing helpers shared by the random scene generators (random_scene, wide_scene): one seeded
// random stream, outlines, placement tests and object colours. Internal to synth.
#pragma once

#include <opencv2/core.hpp>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace camruler::synth {

// Every draw of a scene comes from one std::mt19937_64 in a fixed order, so a seed reproduces
// the scene on any machine.
class Draw {
 public:
  explicit Draw(uint64_t seed) : rng_(seed * 0x9E3779B97F4A7C15ull + 0x5CA1AB1Eull) {}
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }
  int integer(int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng_); }
  double log_uniform(double a, double b) { return std::exp(uniform(std::log(a), std::log(b))); }
  bool chance(double p) { return uniform(0, 1) < p; }
  uint64_t raw() { return rng_(); }

 private:
  std::mt19937_64 rng_;
};

using Poly = std::vector<cv::Point2d>;

// An ellipse of semi-axes a, b centred on the origin, n points counter-clockwise.
Poly ellipse_outline(double a, double b, int n);

// Rotated by `angle` about the origin, then moved to `center`.
Poly transform(const Poly& p, double angle, const cv::Point2d& center);

// Largest separating-axis gap between two convex polygons: a lower bound of their distance
// (negative when they overlap), so requiring gap >= a margin is conservative.
double separation(const Poly& a, const Poly& b);

cv::Vec3d hsv_to_bgr(double h, double s, double v);

// Dark or saturated, clearly darker than white paper (luma <= ~150).
cv::Vec3d object_colour(Draw& draw);

}  // namespace camruler::synth
