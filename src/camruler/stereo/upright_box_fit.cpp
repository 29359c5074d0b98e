#include "camruler/stereo/upright_box_fit.h"

#include <algorithm>
#include <cmath>

namespace camruler::stereo {

namespace {

constexpr double kNoiseSpread = 3;
constexpr double kLow = 0.03, kHigh = 1 - 0.03;

double quantile(std::vector<double>& v, double q) {
  const size_t k = std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + long(k), v.end());
  return v[k];
}

// The [low, high] quantile range of values, widened to the full range of an even spread.
struct Extent {
  double lo = 0, hi = 0;
  double size() const { return hi - lo; }
  double mid() const { return 0.5 * (lo + hi); }
};
Extent spread_extent(std::vector<double>& v) {
  const double lo = quantile(v, kLow), hi = quantile(v, kHigh);
  const double grow = (hi - lo) * kLow / (kHigh - kLow);
  return {lo - grow, hi + grow};
}

struct Rectangle {
  double angle = 0;  // radians, of the first side's direction in the ground coordinates
  Extent along, across;
  double area() const { return along.size() * across.size(); }
};

Rectangle rectangle_at(const std::vector<cv::Point2d>& ground, double angle, std::vector<double>& a,
                       std::vector<double>& b) {
  const double c = std::cos(angle), s = std::sin(angle);
  a.resize(ground.size());
  b.resize(ground.size());
  for (size_t i = 0; i < ground.size(); ++i) {
    a[i] = c * ground[i].x + s * ground[i].y;
    b[i] = -s * ground[i].x + c * ground[i].y;
  }
  return {angle, spread_extent(a), spread_extent(b)};
}

// How closely the points hug the rectangle's sides at this direction (the closeness criterion
// of L-shape fitting): each point counts 1 / its distance to the nearest side, at least d0. A
// box's visible faces lie on two sides of the right rectangle; depth noise thickens them, which
// the criterion tolerates where a minimum area does not.
double closeness(const Rectangle& r, const std::vector<double>& a, const std::vector<double>& b,
                 double d0) {
  double score = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    const double da = std::min(a[i] - r.along.lo, r.along.hi - a[i]);
    const double db = std::min(b[i] - r.across.lo, r.across.hi - b[i]);
    score += 1 / std::max(d0, std::max(0.0, std::min(da, db)));
  }
  return score;
}

// The best rectangle over directions 3 degrees apart, then 0.25 degree around the best.
Rectangle best_rectangle(const std::vector<cv::Point2d>& ground, double d0) {
  std::vector<double> a, b;
  const double deg = CV_PI / 180;
  Rectangle best;
  double best_score = -1;
  auto consider = [&](double angle) {
    const Rectangle r = rectangle_at(ground, angle, a, b);
    const double score = closeness(r, a, b, d0);
    if (score > best_score) {
      best_score = score;
      best = r;
    }
  };
  for (int k = 0; k < 30; ++k) consider(3 * k * deg);
  const double coarse = best.angle;
  for (int k = -12; k <= 12; ++k) consider(coarse + k * 0.25 * deg);
  return best;
}

cv::Vec3d unit(const cv::Vec3d& v) {
  const double n = cv::norm(v);
  return n > 0 ? v / n : v;
}

}  // namespace

std::optional<FittedBox3d> fit_upright_box(const std::vector<cv::Point3f>& points,
                                           const cv::Vec3d& up_in,
                                           std::optional<double> ground_level,
                                           double depth_noise_mm) {
  const cv::Vec3d up = unit(up_in);
  if (points.size() < 10 || cv::norm(up_in) == 0) return std::nullopt;
  // Ground coordinates: e1 the camera's x axis laid on the ground, e2 forward.
  const cv::Vec3d e1 = unit(cv::Vec3d(1, 0, 0) - up * up[0]);
  const cv::Vec3d e2 = up.cross(e1);
  // At most 1500 points are fitted (an even subsample): the fit's cost stays bounded.
  const size_t step = std::max<size_t>(1, points.size() / 1500);
  std::vector<cv::Point2d> ground;
  std::vector<double> heights;
  for (size_t i = 0; i < points.size(); i += step) {
    const cv::Vec3d p(points[i].x, points[i].y, points[i].z);
    ground.emplace_back(p.dot(e1), p.dot(e2));
    heights.push_back(p.dot(up));
  }
  const Rectangle rect = best_rectangle(ground, std::max(depth_noise_mm, 1.0));
  FittedBox3d box;
  box.up = up;
  box.points = int(points.size());
  // Heights widened like the sides: from the ground, the top quantile of an even spread over
  // [ground, top] is kHigh of the way up.
  double bottom = 0;
  if (ground_level) {
    bottom = *ground_level;
    box.height_mm = std::max(0.0, (quantile(heights, kHigh) - bottom) / kHigh);
  } else {
    const Extent vertical = spread_extent(heights);
    bottom = vertical.lo;
    box.height_mm = vertical.size();
  }
  box.height_from_ground = ground_level.has_value();
  // The side across the line of sight (to the rectangle's centre) is the width.
  const double c = std::cos(rect.angle), s = std::sin(rect.angle);
  const cv::Vec2d axis_a(c, s), axis_b(-s, c);
  const cv::Vec2d centre = axis_a * rect.along.mid() + axis_b * rect.across.mid();
  const cv::Vec2d sight = centre / std::max(1e-9, cv::norm(centre));
  const bool a_is_width = std::abs(axis_a.dot(sight)) <= std::abs(axis_b.dot(sight));
  const cv::Vec2d width_dir = a_is_width ? axis_a : axis_b;
  // Depth noise spreads the points along the line of sight by about this much (the quantile
  // range of a noise of about depth_noise_mm), which is not the object's.
  auto without_noise = [&](double size, const cv::Vec2d& axis) {
    return std::max(0.0, size - kNoiseSpread * depth_noise_mm * std::abs(axis.dot(sight)));
  };
  box.width_mm = a_is_width ? without_noise(rect.along.size(), axis_a)
                            : without_noise(rect.across.size(), axis_b);
  box.depth_mm = a_is_width ? without_noise(rect.across.size(), axis_b)
                            : without_noise(rect.along.size(), axis_a);
  box.width_axis = unit(e1 * width_dir[0] + e2 * width_dir[1]);
  double yaw = std::atan2(width_dir[1], width_dir[0]) * 180 / CV_PI;
  if (yaw <= -90) yaw += 180;
  if (yaw > 90) yaw -= 180;
  box.yaw_deg = yaw;
  box.depth_observed = box.depth_mm > std::max(2 * depth_noise_mm, 0.1 * box.width_mm);
  box.center_mm = e1 * centre[0] + e2 * centre[1] + up * (bottom + 0.5 * box.height_mm);
  return box;
}

}  // namespace camruler::stereo
