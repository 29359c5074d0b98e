#include "camruler/plane/board_search.h"

#include "camruler/plane/hough_board_finder.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace camruler::plane {

const char* board_finder_name(BoardFinder finder) {
  switch (finder) {
    case BoardFinder::kOpenCvSB:
      return "sb";
    case BoardFinder::kOpenCvClassic:
      return "classic";
    case BoardFinder::kHough:
      return "hough";
  }
  return "sb";
}

std::optional<BoardFinder> parse_board_finder(const std::string& name) {
  for (BoardFinder f : {BoardFinder::kOpenCvSB, BoardFinder::kOpenCvClassic, BoardFinder::kHough}) {
    if (name == board_finder_name(f)) return f;
  }
  return std::nullopt;
}

std::optional<BoardSpec> parse_board_spec(const std::string& cols_x_rows, double square_mm) {
  BoardSpec board;
  char x = 0, extra = 0;
  if (std::sscanf(cols_x_rows.c_str(), "%d%c%d%c", &board.inner_cols, &x, &board.inner_rows,
                  &extra) != 3 ||
      (x != 'x' && x != 'X'))
    return std::nullopt;
  board.square_mm = square_mm;
  if (!board.valid()) return std::nullopt;
  return board;
}

namespace {

cv::Mat to_gray(const cv::Mat& image) {
  if (image.channels() == 1) return image;
  cv::Mat gray;
  cv::cvtColor(image, gray, image.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  return gray;
}

// Smallest distance between neighbouring corners of the grid (px): sizes the refinement window.
double min_corner_spacing(const std::vector<cv::Point2f>& corners, int cols) {
  double best = 1e9;
  for (size_t k = 0; k < corners.size(); ++k) {
    if ((k + 1) % cols != 0 && k + 1 < corners.size())
      best = std::min(best, double(cv::norm(corners[k + 1] - corners[k])));
    if (k + cols < corners.size())
      best = std::min(best, double(cv::norm(corners[k + cols] - corners[k])));
  }
  return best;
}

void refine_full_resolution(const cv::Mat& gray, std::vector<cv::Point2f>& corners, int cols) {
  const double spacing = min_corner_spacing(corners, cols);
  const int half = std::clamp(int(spacing * 0.25), 2, 15);
  cv::cornerSubPix(gray, corners, cv::Size(half, half), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 0.01));
}

// A finder's answer is used only if it is a grid of distinct corners inside the image.
bool plausible(const std::vector<cv::Point2f>& corners, const BoardSpec& board, cv::Size size) {
  if (corners.size() != size_t(board.inner_cols) * size_t(board.inner_rows)) return false;
  for (const cv::Point2f& p : corners)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || p.x < 0 || p.y < 0 || p.x > size.width ||
        p.y > size.height)
      return false;
  return min_corner_spacing(corners, board.inner_cols) >= 1.0;
}

// The OpenCV flags: on the reduced copy the classic finder's quick reject keeps a photo without
// a board fast; at full resolution each finder runs with OpenCV's own defaults, so that the
// search finds every board a plain OpenCV call finds. SB's image normalisation (histogram
// equalisation) is left off everywhere: on a large dark table or under a highlight it
// stretches the table's noise and compresses the board's contrast, and SB then fails where
// it succeeds without it.
int opencv_flags(BoardFinder finder, bool reduced) {
  if (finder == BoardFinder::kOpenCvSB) return 0;
  const int defaults = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE;
  return reduced ? defaults | cv::CALIB_CB_FAST_CHECK : defaults;
}

// One finder on the image reduced to at most max_side_px; corners refined at full resolution.
std::optional<std::vector<cv::Point2f>> find_once(const cv::Mat& gray, const BoardSpec& board,
                                                  BoardFinder finder, int max_side_px) {
  if (finder == BoardFinder::kHough) {
    auto corners = find_board_corners_hough(gray, board, max_side_px);
    if (corners && !plausible(*corners, board, gray.size())) return std::nullopt;
    return corners;
  }
  const int side = std::max(gray.cols, gray.rows);
  const double scale = side > max_side_px ? double(max_side_px) / side : 1.0;
  cv::Mat small = gray;
  if (scale < 1.0) cv::resize(gray, small, cv::Size(), scale, scale, cv::INTER_AREA);
  const cv::Size pattern(board.inner_cols, board.inner_rows);
  const int flags = opencv_flags(finder, scale < 1.0);
  std::vector<cv::Point2f> corners;
  const bool found = finder == BoardFinder::kOpenCvSB
                         ? cv::findChessboardCornersSB(small, pattern, corners, flags)
                         : cv::findChessboardCorners(small, pattern, corners, flags);
  if (!found || !plausible(corners, board, small.size())) return std::nullopt;
  for (cv::Point2f& p : corners)
    p = cv::Point2f(float((p.x + 0.5) / scale - 0.5), float((p.y + 0.5) / scale - 0.5));
  refine_full_resolution(gray, corners, board.inner_cols);
  return corners;
}

struct Step {
  BoardFinder finder;
  int max_side_px;
};

// Cheapest first: the reduced copy, then SB at full resolution (its time grows with the
// pixels), the Hough finder; the classic finder at full resolution only when asked for, since
// its time is unbounded in practice: where its quick check passes (a board of another size, a
// partly covered board, or only skin or wood texture at high resolution), it can search for
// minutes on a large photo.
std::vector<Step> search_steps(const BoardSearchOptions& o, int image_side) {
  const int reduced = std::max(1, o.search_max_side_px);
  const int full = std::max(reduced, o.full_max_side_px);
  std::vector<Step> steps{{o.first, reduced}};
  if (!o.fall_back) return steps;
  auto add = [&](BoardFinder finder, int side) {
    for (const Step& s : steps)
      if (s.finder == finder && std::min(s.max_side_px, image_side) == std::min(side, image_side))
        return;
    steps.push_back({finder, side});
  };
  add(BoardFinder::kOpenCvSB, reduced);
  add(BoardFinder::kOpenCvClassic, reduced);
  add(BoardFinder::kOpenCvSB, full);
  add(BoardFinder::kHough, reduced);
  if (o.exhaustive) add(BoardFinder::kOpenCvClassic, full);
  return steps;
}

}  // namespace

std::optional<std::vector<cv::Point2f>> find_board_corners(const cv::Mat& image,
                                                           const BoardSpec& board,
                                                           BoardFinder finder,
                                                           int search_max_side_px) {
  if (image.empty() || !board.valid()) return std::nullopt;
  return find_once(to_gray(image), board, finder, std::max(1, search_max_side_px));
}

BoardSearch search_board(const cv::Mat& image, const BoardSpec& board,
                         const BoardSearchOptions& options) {
  BoardSearch search;
  if (image.empty() || !board.valid()) return search;
  const cv::Mat gray = to_gray(image);
  const int side = std::max(gray.cols, gray.rows);
  for (const Step& step : search_steps(options, side)) {
    const auto start = std::chrono::steady_clock::now();
    auto corners = find_once(gray, board, step.finder, step.max_side_px);
    BoardSearchAttempt attempt;
    attempt.finder = step.finder;
    attempt.searched_side_px = std::min(side, step.max_side_px);
    attempt.found = corners.has_value();
    attempt.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    search.attempts.push_back(attempt);
    if (corners) {
      search.corners = std::move(corners);
      search.finder = step.finder;
      search.searched_side_px = attempt.searched_side_px;
      return search;
    }
  }
  return search;
}

}  // namespace camruler::plane
