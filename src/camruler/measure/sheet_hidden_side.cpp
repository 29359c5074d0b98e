#include "camruler/measure/sheet_hidden_side.h"

#include "camruler/measure/sheet_orientation.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace camruler::measure {
namespace {

// The three sides the completion rests on must each be a clean edge over most of their length.
constexpr double kMinSupport = 0.45;
constexpr double kMinSpan = 0.6;
// Walking along an edge: step, px, and the gap (px) after which the edge has ended.
constexpr double kWalkStep = 2.0;
constexpr double kMaxGap = 12.0;
// An edge point belongs to the line it is looked for on within this distance, px.
constexpr double kOnLine = 1.5;
// The stub must be this long, px and fraction of its side, with this share of its samples on the
// completed line.
constexpr double kMinStubPx = 24.0;
constexpr double kMinStubFraction = 0.04;
// Directions tried for the hidden side about the coarse one, degrees.
constexpr double kMaxTurnDeg = 25.0;
// The completed quadrilateral must be the reference rectangle this closely (the shape error of
// rectangle_in_perspective.h).
constexpr double kMaxShapeError = 0.01;
// Of the samples along the hidden part, at most this share may see bare paper or bare table on
// both sides of the line.
constexpr double kMaxUncovered = 0.15;
// Beyond a visible corner, along the side that ends there, at least this share is bare table.
constexpr double kMinTableBeyond = 0.75;

cv::Point2d unit(const cv::Point2d& v) {
  return v / std::max(cv::norm(v), 1e-12);
}

cv::Point2d outward_normal(const cv::Point2d& a, const cv::Point2d& b, const cv::Point2d& centre) {
  const cv::Point2d d = unit(b - a);
  cv::Point2d n(d.y, -d.x);
  if (n.dot((a + b) * 0.5 - centre) < 0) n = -n;
  return n;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

struct Walk {
  double length = 0;  // px from the start to the last edge point found
  std::vector<EdgeSample> points;
  int samples = 0;
};

// Follows the paper's edge along `line` from `start` in direction `dir`, up to `max_len` px,
// until it has been missing for kMaxGap px.
Walk follow_edge(const cv::Mat& gray, const Line2d& line, const cv::Point2d& start,
                 const cv::Point2d& dir, const cv::Point2d& outward, double max_len,
                 double blur_sigma_px) {
  Walk w;
  double gap = 0;
  for (double t = 0; t <= max_len && gap <= kMaxGap; t += kWalkStep) {
    const cv::Point2d q = start + t * dir;
    auto e = paper_edge_near(gray, q, outward, 3.0, blur_sigma_px);
    ++w.samples;
    if (e && std::abs(line.signed_distance(e->point)) < kOnLine) {
      w.length = t;
      w.points.push_back(*e);
      gap = 0;
    } else {
      gap += kWalkStep;
    }
  }
  // Samples past the last edge point are the gap that ended the walk, not part of it.
  w.samples = std::min(w.samples, int(w.length / kWalkStep) + 1);
  return w;
}

// Where the edge of `side` ends towards `corner_estimate`: its farthest inlier, followed on.
cv::Point2d visible_end(const cv::Mat& gray, const SideSupport& side, const cv::Point2d& outward,
                        const cv::Point2d& corner_estimate, double reach, double blur_sigma_px) {
  const Line2d& line = side.line;
  cv::Point2d dir = line.direction;
  if ((corner_estimate - line.point).dot(dir) < 0) dir = -dir;
  double t0 = -1e18;
  for (const auto& p : side.inlier_points) t0 = std::max(t0, (p - line.point).dot(dir));
  const cv::Point2d start = line.point + t0 * dir;
  const double to_corner = (corner_estimate - start).dot(dir);
  const Walk w =
      follow_edge(gray, line, start, dir, outward, std::max(0.0, to_corner) + reach, blur_sigma_px);
  return start + w.length * dir;
}

struct Completion {
  QuadFit fit;
  double shape_error = 1;
};

// The quadrilateral of the three fitted sides and the hidden side through `p` along `dir`.
std::optional<ImageQuad> quad_with(const QuadFit& three, int hidden, const Line2d& side_line) {
  ImageQuad q;
  for (int i = 0; i < 4; ++i) {
    const Line2d& before = i == (hidden + 1) % 4 ? side_line : three.sides[(i + 3) % 4].line;
    const Line2d& after = i == hidden ? side_line : three.sides[i].line;
    auto p = intersect(before, after);
    if (!p) return std::nullopt;
    q[i] = *p;
  }
  if (!quad_is_convex(q) || quad_signed_area(q) <= 0) return std::nullopt;
  return q;
}

double shape_error_of(const ImageQuad& q, double aspect, const cv::Size& size) {
  auto o = orient_sheet(q, aspect, size);
  return o ? o->fit.error : 1e9;
}

struct Stub {
  Line2d line;
  double length = 0;  // px from the corner to its last edge point
  std::vector<EdgeSample> points;
  int samples = 0;  // positions sampled over that length
};

// The visible piece of a hidden side leaving `corner`: edge points across `base` (within
// kMaxTurnDeg of it) at growing distances, the direction through the corner that most of the
// nearest ones agree on, and the line fitted to the contiguous run of them from the corner.
std::optional<Stub> stub_from(const cv::Mat& gray, const cv::Point2d& corner,
                              const cv::Point2d& base, const cv::Point2d& outward, double max_len,
                              double blur_sigma_px) {
  struct Found {
    double d;
    EdgeSample e;
  };
  std::vector<Found> found;
  const double slope = std::tan(kMaxTurnDeg * CV_PI / 180);
  for (double d = 2 * kWalkStep; d <= max_len; d += kWalkStep) {
    const cv::Point2d p = corner + d * base;
    if (auto e = paper_edge_near(gray, p, outward, std::min(40.0, 3.0 + slope * d), blur_sigma_px))
      found.push_back({d, *e});
  }
  // The direction with the longest run of agreeing points from the corner.
  double best_length = 0;
  std::optional<Stub> best;
  for (const Found& h : found) {
    const Line2d line{corner, unit(h.e.point - corner)};
    Stub s;
    s.line = line;
    double gap_start = 0;
    for (const Found& f : found) {
      if (f.d - gap_start > kMaxGap && !s.points.empty()) break;
      if (f.d - gap_start > kMaxGap + 2 * kWalkStep && s.points.empty()) break;
      if (std::abs(line.signed_distance(f.e.point)) < kOnLine) {
        s.points.push_back(f.e);
        s.length = f.d;
        gap_start = f.d;
      }
    }
    if (s.length > best_length) best_length = s.length, best = std::move(s);
  }
  if (!best || best->points.size() < 4) return std::nullopt;
  std::vector<cv::Point2d> points;
  for (const EdgeSample& e : best->points) points.push_back(e.point);
  auto fit = fit_line_tls(points);
  if (!fit) return std::nullopt;
  best->line = *fit;
  if (best->line.direction.dot(base) < 0) best->line.direction = -best->line.direction;
  best->samples = int(best->length / kWalkStep) - 1;
  return best;
}

// Share of the points beyond `corner` along `dir` (8 to 24 px from it) whose luma is the
// table's: at a true corner the paper ends there, where an object merely covers the side the
// object goes on.
double table_beyond(const cv::Mat& gray, const cv::Point2d& corner, const cv::Point2d& dir,
                    double offset, double paper, double table) {
  const double tolerance = std::max(6.0, 0.25 * std::abs(paper - table));
  int on_table = 0, counted = 0;
  for (double d = 8; d <= 24; d += 2) {
    const cv::Point2d r = corner + (d + offset) * dir;
    const int x = int(std::lround(r.x)), y = int(std::lround(r.y));
    if (x < 0 || y < 0 || x >= gray.cols || y >= gray.rows) continue;
    ++counted;
    on_table += std::abs(gray.at<float>(y, x) - table) < tolerance;
  }
  return counted > 0 ? double(on_table) / counted : 0.0;
}

// Share of samples along a-b (every 8 px) where both sides of the line look like bare paper or
// both like bare table: there the side would be visible, so it is not hidden there.
double uncovered_share(const cv::Mat& gray, const cv::Point2d& a, const cv::Point2d& b,
                       const cv::Point2d& outward, double offset, double paper, double table) {
  const double tolerance = std::max(6.0, 0.25 * std::abs(paper - table));
  const double len = cv::norm(b - a);
  const int n = std::max(4, int(len / 8));
  int uncovered = 0, counted = 0;
  for (int i = 0; i < n; ++i) {
    const cv::Point2d q = a + (i + 0.5) / n * (b - a);
    const cv::Point2d in = q - offset * outward, out = q + offset * outward;
    auto luma = [&](const cv::Point2d& r) {
      const int x = int(std::lround(r.x)), y = int(std::lround(r.y));
      return x >= 0 && y >= 0 && x < gray.cols && y < gray.rows ? double(gray.at<float>(y, x))
                                                                : -1.0;
    };
    const double li = luma(in), lo = luma(out);
    if (li < 0 || lo < 0) continue;
    ++counted;
    const bool both_paper = std::abs(li - paper) < tolerance && std::abs(lo - paper) < tolerance;
    const bool both_table = std::abs(li - table) < tolerance && std::abs(lo - table) < tolerance;
    uncovered += both_paper || both_table;
  }
  return counted > 0 ? double(uncovered) / counted : 1.0;
}

// The completion from the visible corner at `end` (hidden or hidden + 1).
std::optional<Completion> complete_from(const cv::Mat& gray, const QuadFit& three, int hidden,
                                        int end, double aspect, const cv::Size& size,
                                        double blur_sigma_px) {
  const int adjacent = end == hidden ? (hidden + 3) % 4 : (hidden + 1) % 4;
  const int far_end = end == hidden ? (hidden + 1) % 4 : hidden;
  const cv::Point2d centre = quad_centre(three.quad);
  const ImageQuad& q = three.quad;
  const SideSupport& adj = three.sides[adjacent];
  const cv::Point2d adj_out = outward_normal(q[adjacent], q[(adjacent + 1) % 4], centre);
  const double side_len = cv::norm(q[far_end] - q[end]);
  const cv::Point2d corner = visible_end(gray, adj, adj_out, q[end], 0.5 * side_len, blur_sigma_px);
  const cv::Point2d base = unit(q[far_end] - q[end]);
  auto stub = stub_from(gray, corner, base, outward_normal(q[end], q[far_end], centre),
                        0.5 * side_len, blur_sigma_px);
  if (!stub) return std::nullopt;
  const Line2d* line = &stub->line;
  auto quad = quad_with(three, hidden, *line);
  if (!quad || !quad_inside_image(*quad, size, 2.0)) return std::nullopt;
  const double error = shape_error_of(*quad, aspect, size);
  const cv::Point2d far = (*quad)[far_end];
  const cv::Point2d dir = unit(far - corner);
  const cv::Point2d out = outward_normal(corner, far, quad_centre(*quad));
  const double len = cv::norm(far - corner);
  if (error > kMaxShapeError) return std::nullopt;
  if (stub->length < std::max(kMinStubPx, kMinStubFraction * len)) return std::nullopt;
  if (double(stub->points.size()) < 0.7 * stub->samples) return std::nullopt;
  // The rest of the side must be covered.
  std::vector<double> paper_levels, table_levels;
  for (int i = 0; i < 4; ++i) {
    if (i == hidden) continue;
    paper_levels.push_back(three.sides[i].inside_luma);
    table_levels.push_back(three.sides[i].inside_luma - three.sides[i].contrast);
  }
  const double offset = 6.0 + 1.5 * blur_sigma_px;
  const double paper = median(paper_levels), table = median(table_levels);
  // Along the adjacent side, from its other corner through this one.
  const cv::Point2d beyond = unit(corner - q[end == hidden ? (hidden + 3) % 4 : (hidden + 2) % 4]);
  if (table_beyond(gray, corner, beyond, offset, paper, table) < kMinTableBeyond)
    return std::nullopt;
  if (uncovered_share(gray, corner + stub->length * dir, far, out, offset, paper, table) >
      kMaxUncovered)
    return std::nullopt;

  Completion c;
  c.fit = three;
  c.fit.quad = *quad;
  c.shape_error = error;
  SideSupport& s = c.fit.sides[hidden];
  s = SideSupport{};
  s.line = *line;
  s.completed_from_shape = true;
  s.samples = stub->samples;
  s.inliers = int(stub->points.size());
  s.span = stub->length / len;
  std::vector<double> steps, insides;
  double sum2 = 0;
  for (const EdgeSample& e : stub->points) {
    s.inlier_points.push_back(e.point);
    steps.push_back(e.inside - e.outside);
    insides.push_back(e.inside);
    sum2 += std::pow(line->signed_distance(e.point), 2);
  }
  s.rms_px = std::sqrt(sum2 / std::max<size_t>(1, stub->points.size()));
  s.contrast = median(steps);
  s.inside_luma = median(insides);
  int samples = 0, inliers = 0;
  double all2 = 0;
  for (const SideSupport& side : c.fit.sides) {
    samples += side.samples;
    inliers += side.inliers;
    all2 += side.rms_px * side.rms_px * side.inliers;
  }
  c.fit.inlier_fraction = double(inliers) / std::max(samples, 1);
  c.fit.rms_px = std::sqrt(all2 / std::max(inliers, 1));
  return c;
}

}  // namespace

std::optional<QuadFit> complete_hidden_side(const cv::Mat& gray, const cv::Mat& bgr,
                                            const QuadFit& three, int hidden_side, double aspect,
                                            const cv::Size& image_size, double blur_sigma_px) {
  if (hidden_side < 0 || hidden_side > 3) return std::nullopt;
  for (int i = 0; i < 4; ++i) {
    if (i == hidden_side) continue;
    if (three.sides[i].support() < kMinSupport || three.sides[i].span < kMinSpan)
      return std::nullopt;
  }
  std::optional<Completion> best;
  for (int end : {hidden_side, (hidden_side + 1) % 4}) {
    auto c = complete_from(gray, three, hidden_side, end, aspect, image_size, blur_sigma_px);
    if (c && (!best || c->fit.sides[hidden_side].span > best->fit.sides[hidden_side].span))
      best = std::move(c);
  }
  if (!best) return std::nullopt;
  measure_outside_colour(bgr, blur_sigma_px, best->fit);
  return best->fit;
}

}  // namespace camruler::measure
