#include "camruler/measure/sheet_line_candidates.h"

#include "camruler/core/line2d.h"
#include "camruler/measure/sheet_orientation.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <optional>

namespace camruler::measure {
namespace {

constexpr int kMaxSegments = 300;  // longest Hough segments kept
constexpr int kMaxLines = 40;      // merged lines kept, most supported first
// Shape error (core/rectangle_in_perspective.h) of a coarse quadrilateral at which its prior is
// multiplied by exp(-1/2), and the plausibility below which it is not considered.
constexpr double kCoarseShapeTolerance = 0.08;
constexpr double kMinPlausibility = 0.05;

struct EdgeLine {
  Line2d line;
  cv::Point2d bright_normal;    // unit normal towards the brighter side
  double support = 0;           // total length of its segments, px
  double t_min = 0, t_max = 0;  // extent of its segments along `line.direction`
  cv::Point2d middle() const { return line.point + 0.5 * (t_min + t_max) * line.direction; }
};

struct Gradients {
  cv::Mat gx, gy;  // CV_32F, Sobel of the blurred grey image
  double at(const cv::Mat& g, int x, int y) const { return g.at<float>(y, x); }
  // Gradient along `n` at the pixel nearest to p; 0 outside.
  double along(const cv::Point2d& p, const cv::Point2d& n) const {
    const int x = int(std::lround(p.x)), y = int(std::lround(p.y));
    if (x < 0 || y < 0 || x >= gx.cols || y >= gx.rows) return 0;
    return at(gx, x, y) * n.x + at(gy, x, y) * n.y;
  }
};

// Median gradient magnitude (Sobel/8, grey levels per pixel): the table's texture and the noise.
double median_gradient(const Gradients& g) {
  cv::Mat magnitude;
  cv::magnitude(g.gx, g.gy, magnitude);
  std::vector<float> values;
  values.reserve(magnitude.total() / 16 + 1);
  for (int y = 0; y < magnitude.rows; y += 4)
    for (int x = 0; x < magnitude.cols; x += 4) values.push_back(magnitude.at<float>(y, x));
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

// `min_gradient`: grey levels per pixel. Canny's thresholds are on the unnormalised Sobel (x8).
std::vector<cv::Vec4i> long_segments(const cv::Mat& gray, double min_gradient) {
  const int max_side = std::max(gray.cols, gray.rows);
  cv::Mat edges;
  cv::Canny(gray, edges, 8 * min_gradient, 20 * min_gradient, 3, true);
  const double min_length = 0.05 * max_side;
  std::vector<cv::Vec4i> segments;
  cv::HoughLinesP(edges, segments, 1, CV_PI / 360, int(0.6 * min_length), min_length,
                  0.01 * max_side);
  auto length = [](const cv::Vec4i& s) { return std::hypot(s[2] - s[0], s[3] - s[1]); };
  std::sort(segments.begin(), segments.end(),
            [&](const cv::Vec4i& a, const cv::Vec4i& b) { return length(a) > length(b); });
  if (int(segments.size()) > kMaxSegments) segments.resize(kMaxSegments);
  return segments;
}

// Collinear segments (longest first) joined into lines; each line's polarity from the gradient
// sampled along its segments.
std::vector<EdgeLine> merge_segments(const std::vector<cv::Vec4i>& segments, const Gradients& g) {
  std::vector<EdgeLine> lines;
  std::vector<double> polarity;
  for (const cv::Vec4i& s : segments) {
    const cv::Point2d a(s[0], s[1]), b(s[2], s[3]);
    const double len = cv::norm(b - a);
    if (len < 1) continue;
    const cv::Point2d d = (b - a) / len;
    double pol = 0;
    const cv::Point2d n(-d.y, d.x);
    for (double t = 0; t <= len; t += 2) pol += g.along(a + t * d, n);
    EdgeLine* target = nullptr;
    for (EdgeLine& l : lines) {
      if (std::abs(l.line.direction.dot(d)) < std::cos(CV_PI / 120)) continue;
      if (std::abs(l.line.signed_distance(a)) > 2.0 || std::abs(l.line.signed_distance(b)) > 2.0)
        continue;
      target = &l;
      break;
    }
    if (target) {
      const double ta = (a - target->line.point).dot(target->line.direction);
      const double tb = (b - target->line.point).dot(target->line.direction);
      target->t_min = std::min({target->t_min, ta, tb});
      target->t_max = std::max({target->t_max, ta, tb});
      target->support += len;
      polarity[target - lines.data()] += pol * (n.dot(target->bright_normal) >= 0 ? 1 : -1);
      continue;
    }
    EdgeLine l;
    l.line = Line2d{a, d};
    l.bright_normal = n;  // sign fixed below from the accumulated polarity
    l.support = len;
    l.t_min = 0;
    l.t_max = len;
    lines.push_back(l);
    polarity.push_back(pol);
  }
  // Sobel gradient points towards the brighter side.
  for (size_t i = 0; i < lines.size(); ++i)
    if (polarity[i] < 0) lines[i].bright_normal *= -1.0;
  // The best supported lines: a faint paper edge on a textured table comes in several short
  // segments, which only together outweigh the texture's single ones.
  std::stable_sort(lines.begin(), lines.end(),
                   [](const EdgeLine& a, const EdgeLine& b) { return a.support > b.support; });
  if (int(lines.size()) > kMaxLines) lines.resize(kMaxLines);
  return lines;
}

// Fraction of the side a-b (5-95 % of its length) where the gradient towards `inward` exceeds
// `min_gradient` within a pixel of the side.
double side_support(const Gradients& g, const cv::Point2d& a, const cv::Point2d& b,
                    const cv::Point2d& inward, double min_gradient) {
  const double len = cv::norm(b - a);
  const int n = std::max(8, int(len / 2));
  int hits = 0;
  for (int i = 0; i < n; ++i) {
    const cv::Point2d p = a + (0.05 + 0.9 * (i + 0.5) / n) * (b - a);
    const double best =
        std::max({g.along(p, inward), g.along(p + inward, inward), g.along(p - inward, inward)});
    hits += best > min_gradient;
  }
  return double(hits) / n;
}

struct OppositePair {
  int a = 0, b = 0;
};

bool faces(const EdgeLine& from, const EdgeLine& to) {
  return from.bright_normal.dot(to.middle() - from.middle()) > 0;
}

// The lines of one scale: `small_bgr` downscaled by `downscale` (1: as it is), with the gradients
// they were found on, in that scale's pixels.
struct ScaleLines {
  cv::Mat gray;
  Gradients g;
  double min_gradient = 0;
  std::vector<EdgeLine> lines;
};

ScaleLines lines_at_scale(const cv::Mat& small_bgr, double downscale) {
  ScaleLines s;
  cv::Mat bgr = small_bgr;
  if (downscale < 1.0) cv::resize(small_bgr, bgr, cv::Size(), downscale, downscale, cv::INTER_AREA);
  cv::cvtColor(bgr, s.gray, cv::COLOR_BGR2GRAY);
  cv::GaussianBlur(s.gray, s.gray, cv::Size(0, 0), 1.0);
  // Scaled by 1/8: the slope in grey levels per pixel (a step of s levels reads about s/2.5).
  cv::Sobel(s.gray, s.g.gx, CV_32F, 1, 0, 3, 1.0 / 8);
  cv::Sobel(s.gray, s.g.gy, CV_32F, 0, 1, 3, 1.0 / 8);
  // An edge must stand out of the table's texture and the noise; paper on a white desk is a step
  // of a few grey levels, so the floor is low.
  s.min_gradient = std::max(0.8, 2.5 * median_gradient(s.g));
  s.lines = merge_segments(long_segments(s.gray, s.min_gradient), s.g);
  return s;
}

// 1 for a quadrilateral that a plausible camera sees as the reference rectangle, falling to 0 as
// its shape departs from it: coarse corners are a pixel or two off, so the tolerance is wide, but
// the outline of a can or of two unrelated edges is far off.
double shape_plausibility(const ImageQuad& q, double aspect, const cv::Size& size) {
  const auto oriented = orient_sheet(q, aspect, size);
  if (!oriented) return 0;
  const double e = oriented->fit.error / kCoarseShapeTolerance;
  return std::exp(-0.5 * e * e);
}

struct Scored {
  ImageQuad quad;
  double score;
};

// The quadrilaterals of one scale's lines, in that scale's pixels, best first.
std::vector<Scored> scored_quads(const ScaleLines& s, double aspect) {
  const std::vector<EdgeLine>& lines = s.lines;
  const Gradients& g = s.g;
  const double min_gradient = s.min_gradient;
  const cv::Size size = s.gray.size();
  const double min_side = std::min(size.width, size.height);
  const double image_area = double(size.width) * size.height;
  std::vector<OppositePair> pairs;
  for (int i = 0; i < int(lines.size()); ++i)
    for (int j = i + 1; j < int(lines.size()); ++j) {
      const EdgeLine &p = lines[i], &q = lines[j];
      // Opposite sides of a sheet converge in perspective, but not by much.
      if (std::abs(p.line.direction.dot(q.line.direction)) < std::cos(CV_PI / 6)) continue;
      if (std::abs(p.line.signed_distance(q.middle())) < 0.08 * min_side) continue;
      if (faces(p, q) && faces(q, p)) pairs.push_back({i, j});
    }

  std::vector<Scored> scored;
  for (size_t u = 0; u < pairs.size(); ++u)
    for (size_t v = u + 1; v < pairs.size(); ++v) {
      const EdgeLine &l0 = lines[pairs[u].a], &l2 = lines[pairs[u].b];
      const EdgeLine &l1 = lines[pairs[v].a], &l3 = lines[pairs[v].b];
      if (std::abs(l0.line.direction.dot(l1.line.direction)) > std::cos(CV_PI / 5)) continue;
      const std::array<const EdgeLine*, 4> ring{&l0, &l1, &l2, &l3};
      ImageQuad q;
      bool ok = true;
      for (int k = 0; k < 4 && ok; ++k) {
        auto p = intersect(ring[k]->line, ring[(k + 1) % 4]->line);
        ok = p.has_value();
        if (ok) q[k] = *p;
      }
      if (!ok || !quad_is_convex(q)) continue;
      q = clockwise(q);
      const double area = quad_signed_area(q);
      if (area < 0.02 * image_area || area > 0.95 * image_area) continue;
      if (!quad_inside_image(q, size, 0.01 * min_side)) continue;
      const cv::Point2d centre = quad_centre(q);
      double product = 1, worst = 1;
      for (int k = 0; k < 4 && worst > 0.15; ++k) {
        const cv::Point2d a = q[k], b = q[(k + 1) % 4];
        const cv::Point2d d = (b - a) / cv::norm(b - a);
        cv::Point2d inward(-d.y, d.x);
        if (inward.dot(centre - a) < 0) inward = -inward;
        const double s = side_support(g, a, b, inward, min_gradient);
        product *= s;
        worst = std::min(worst, s);
      }
      if (worst <= 0.15) continue;
      // A shape no camera sees as the reference is no sheet, however clean its sides.
      const double plausibility = aspect > 0 ? shape_plausibility(q, aspect, size) : 1.0;
      if (plausibility < kMinPlausibility) continue;
      scored.push_back({q, std::pow(product, 0.25) * plausibility});
    }
  std::sort(scored.begin(), scored.end(),
            [](const Scored& a, const Scored& b) { return a.score > b.score; });
  return scored;
}

}  // namespace

std::vector<QuadCandidate> line_candidates(const cv::Mat& small_bgr, double to_full, double aspect,
                                           double downscale, int max_candidates) {
  std::vector<QuadCandidate> out;
  const ScaleLines lines = lines_at_scale(small_bgr, downscale);
  for (const Scored& s : scored_quads(lines, aspect)) {
    if (int(out.size()) >= max_candidates) break;
    QuadCandidate c;
    for (int k = 0; k < 4; ++k) c.quad[k] = s.quad[k] * (to_full / downscale);
    const double tolerance = 0.02 * quad_diagonal(c.quad);
    const bool duplicate = std::any_of(out.begin(), out.end(), [&](const QuadCandidate& o) {
      return max_corner_distance(c.quad, o.quad) < tolerance;
    });
    if (duplicate) continue;
    c.prior = s.score;
    out.push_back(c);
  }
  return out;
}

}  // namespace camruler::measure
