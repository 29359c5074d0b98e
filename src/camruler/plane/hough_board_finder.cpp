#include "camruler/plane/hough_board_finder.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace camruler::plane {
namespace {

struct Line {
  double rho, theta, votes;
};

cv::Point2d intersect(const Line& a, const Line& b) {
  const double ca = std::cos(a.theta), sa = std::sin(a.theta);
  const double cb = std::cos(b.theta), sb = std::sin(b.theta);
  const double det = ca * sb - sa * cb;
  if (std::abs(det) < 1e-9) return {1e9, 1e9};
  return {(a.rho * sb - b.rho * sa) / det, (ca * b.rho - cb * a.rho) / det};
}

double angle_diff(double a, double b) {  // between undirected line angles, in [0, pi/2]
  double d = std::fmod(std::abs(a - b), CV_PI);
  return std::min(d, CV_PI - d);
}

// Lines of one family sorted by where they cross a reference line of the other family, with
// near duplicates (one edge voting for several neighbouring Hough cells) merged.
std::vector<Line> sorted_family(const std::vector<Line>& family, const Line& reference) {
  const cv::Point2d dir(-std::sin(reference.theta), std::cos(reference.theta));
  // Where each line crosses the reference; the gap between neighbouring distinct lines sets the
  // radius within which weaker lines are duplicates of a stronger one.
  std::vector<double> at;
  for (const Line& l : family) at.push_back(intersect(l, reference).dot(dir));
  std::vector<double> sorted = at;
  std::sort(sorted.begin(), sorted.end());
  std::vector<double> gaps;
  for (size_t k = 1; k < sorted.size(); ++k)
    if (sorted[k] - sorted[k - 1] > 4.0) gaps.push_back(sorted[k] - sorted[k - 1]);
  double radius = 5.0;
  if (!gaps.empty()) {
    std::nth_element(gaps.begin(), gaps.begin() + long(gaps.size() / 2), gaps.end());
    radius = std::max(5.0, 0.3 * gaps[gaps.size() / 2]);
  }
  std::vector<std::pair<double, Line>> pos;
  for (size_t k = 0; k < family.size(); ++k) {  // strongest first: Hough order is by votes
    if (std::abs(at[k]) > 1e8) continue;
    bool duplicate = false;
    for (const auto& [t, kept] : pos) duplicate = duplicate || std::abs(t - at[k]) < radius;
    if (!duplicate) pos.emplace_back(at[k], family[k]);
  }
  std::sort(pos.begin(), pos.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Line> out;
  for (const auto& [t, l] : pos) out.push_back(l);
  return out;
}

double sample(const cv::Mat& gray, const cv::Point2d& p) {
  const int x = int(std::lround(p.x)), y = int(std::lround(p.y));
  if (x < 1 || y < 1 || x >= gray.cols - 1 || y >= gray.rows - 1) return -1;
  double s = 0;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) s += gray.at<uint8_t>(y + dy, x + dx);
  return s / 9.0;
}

// How well the corner grid (na x nb, extended by one cell on every side) looks like a
// checkerboard: the fraction of cells whose brightness follows the alternating pattern.
double checker_score(const cv::Mat& gray, const std::vector<cv::Point2d>& g, int na, int nb) {
  auto corner = [&](int i, int j) {
    // Linear extrapolation one step beyond the grid for the outer ring of cells.
    const int ci = std::clamp(i, 0, na - 1), cj = std::clamp(j, 0, nb - 1);
    cv::Point2d p = g[size_t(cj * na + ci)];
    if (i < 0) p += p - g[size_t(cj * na + 1)];
    if (i >= na) p += p - g[size_t(cj * na + na - 2)];
    if (j < 0) p += p - g[size_t(1 * na + ci)];
    if (j >= nb) p += p - g[size_t((nb - 2) * na + ci)];
    return p;
  };
  std::vector<double> values;
  std::vector<int> parity;
  for (int j = -1; j < nb; ++j)
    for (int i = -1; i < na; ++i) {
      const cv::Point2d c =
          0.25 * (corner(i, j) + corner(i + 1, j) + corner(i, j + 1) + corner(i + 1, j + 1));
      const double v = sample(gray, c);
      if (v < 0) return 0;
      values.push_back(v);
      parity.push_back((i + j + 2) % 2);
    }
  double lo = 0, hi = 0;
  int nlo = 0, nhi = 0;
  for (size_t k = 0; k < values.size(); ++k)
    (parity[k] ? hi : lo) += values[k], ++(parity[k] ? nhi : nlo);
  lo /= nlo, hi /= nhi;
  if (std::abs(hi - lo) < 20) return 0;
  const double mid = 0.5 * (lo + hi);
  const bool hi_bright = hi > lo;
  int good = 0;
  for (size_t k = 0; k < values.size(); ++k)
    good += ((values[k] > mid) == (bool(parity[k]) == hi_bright));
  return double(good) / double(values.size());
}

}  // namespace

std::optional<std::vector<cv::Point2f>> find_board_corners_hough(const cv::Mat& gray_full,
                                                                 const BoardSpec& board,
                                                                 int search_max_side_px) {
  if (gray_full.empty() || gray_full.type() != CV_8UC1 || !board.valid()) return std::nullopt;
  const int side = std::max(gray_full.cols, gray_full.rows);
  const double scale = side > search_max_side_px ? double(search_max_side_px) / side : 1.0;
  cv::Mat gray = gray_full;
  if (scale < 1.0) cv::resize(gray_full, gray, cv::Size(), scale, scale, cv::INTER_AREA);
  cv::Mat blurred, edges, unused;
  cv::GaussianBlur(gray, blurred, cv::Size(5, 5), 1.2);
  const double otsu = cv::threshold(blurred, unused, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  cv::Canny(blurred, edges, std::max(10.0, 0.3 * otsu), std::max(20.0, 0.6 * otsu));
  std::vector<cv::Vec3f> raw;  // rho, theta, votes; sorted by votes
  const int min_votes = std::max(30, int(0.06 * std::min(gray.cols, gray.rows)));
  cv::HoughLines(edges, raw, 1, CV_PI / 360, min_votes);
  if (raw.size() > 300) raw.resize(300);
  if (raw.size() < size_t(board.inner_cols + board.inner_rows)) return std::nullopt;
  std::vector<Line> lines;
  for (const cv::Vec3f& l : raw) lines.push_back({l[0], l[1], l[2]});

  // Two families: the dominant direction (by votes of the strongest lines) and the one most
  // nearly perpendicular to it.
  const double theta_a = lines[0].theta;
  std::optional<double> theta_b;
  for (const Line& l : lines)
    if (angle_diff(l.theta, theta_a) > CV_PI / 4) {
      theta_b = l.theta;
      break;
    }
  if (!theta_b) return std::nullopt;
  const double spread = 25.0 * CV_PI / 180;  // perspective fans a family's lines out
  // Grid lines run the whole board; the border lines half of it (only the dark squares edge
  // them); much weaker lines are clutter.
  std::vector<Line> fa, fb;
  for (const Line& l : lines) {
    if (angle_diff(l.theta, theta_a) < spread)
      fa.push_back(l);
    else if (angle_diff(l.theta, *theta_b) < spread)
      fb.push_back(l);
  }
  auto keep_strong = [](std::vector<Line>& f) {
    const double top = f.empty() ? 0 : f.front().votes;
    f.erase(std::remove_if(f.begin(), f.end(), [&](const Line& l) { return l.votes < 0.3 * top; }),
            f.end());
  };
  keep_strong(fa);
  keep_strong(fb);
  if (fa.empty() || fb.empty()) return std::nullopt;
  std::vector<Line> sa = sorted_family(fa, fb[0]), sb = sorted_family(fb, fa[0]);

  struct Best {
    double score = 0;
    std::vector<cv::Point2d> grid;
    int na = 0, nb = 0;
    bool a_is_cols = true;
  } best;
  for (bool a_is_cols : {true, false}) {
    const int na = a_is_cols ? board.inner_cols : board.inner_rows;
    const int nb = a_is_cols ? board.inner_rows : board.inner_cols;
    for (size_t a0 = 0; a0 + size_t(na) <= sa.size(); ++a0)
      for (size_t b0 = 0; b0 + size_t(nb) <= sb.size(); ++b0) {
        // Family a lines are indexed by i (they cross the b lines at corners (i, j)).
        std::vector<cv::Point2d> g(size_t(na * nb));
        for (int j = 0; j < nb; ++j)
          for (int i = 0; i < na; ++i) g[size_t(j * na + i)] = intersect(sa[a0 + i], sb[b0 + j]);
        const double score = checker_score(gray, g, na, nb);
        if (score > best.score) best = {score, g, na, nb, a_is_cols};
      }
  }
  if (best.score < 0.97) return std::nullopt;

  // To OpenCV's order: inner_cols corners per row.
  std::vector<cv::Point2f> corners(size_t(board.inner_cols * board.inner_rows));
  for (int j = 0; j < best.nb; ++j)
    for (int i = 0; i < best.na; ++i) {
      const cv::Point2d p = best.grid[size_t(j * best.na + i)];
      const int col = best.a_is_cols ? i : j, row = best.a_is_cols ? j : i;
      corners[size_t(row * board.inner_cols + col)] =
          cv::Point2f(float((p.x + 0.5) / scale - 0.5), float((p.y + 0.5) / scale - 0.5));
    }
  double spacing = 1e9;
  for (int r = 0; r < board.inner_rows; ++r)
    for (int c = 0; c + 1 < board.inner_cols; ++c)
      spacing = std::min(spacing, double(cv::norm(corners[size_t(r * board.inner_cols + c + 1)] -
                                                  corners[size_t(r * board.inner_cols + c)])));
  const int half = std::clamp(int(spacing * 0.25), 2, 15);
  cv::cornerSubPix(gray_full, corners, cv::Size(half, half), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 0.01));
  return corners;
}

}  // namespace camruler::plane
