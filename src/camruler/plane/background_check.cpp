#include "camruler/plane/background_check.h"

#include "camruler/plane/board_search.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace camruler::plane {
namespace {

std::string size_text(cv::Size s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height);
}

std::string moved_sentence(double shift_px) {
  char text[320];
  std::snprintf(text, sizeof text,
                "the camera or the board moved since calibration: the board's corners in the "
                "background photo are %.1f px from where they were calibrated; put them back, or "
                "calibrate again on this photo (camruler plane calibrate EMPTY.jpg ... "
                "--keep-background)",
                shift_px);
  return text;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Mean grey level of the (2r+1)^2 window at p; negative outside the image.
double patch_mean(const cv::Mat& gray, const cv::Point2d& p, int r) {
  const int x = int(std::lround(p.x)), y = int(std::lround(p.y));
  if (x - r < 0 || y - r < 0 || x + r >= gray.cols || y + r >= gray.rows) return -1;
  return cv::mean(gray(cv::Rect(x - r, y - r, 2 * r + 1, 2 * r + 1)))[0];
}

// A calibrated corner seen where the calibration put it: the centres of its four squares.
struct CornerSquares {
  std::array<cv::Point2d, 4> centres;  // (+x+y), (-x+y), (-x-y), (+x-y) in the plane frame
  double square_px = 0;                // smallest distance between neighbouring centres
};

// The four squares around the point at_mm of the plane (a corner of the squares' grid).
std::optional<CornerSquares> squares_at(const PlaneCalibration& c, const cv::Point2d& at_mm) {
  const double s = c.board.square_mm;
  const cv::Point2d offsets[4] = {{0.5, 0.5}, {-0.5, 0.5}, {-0.5, -0.5}, {0.5, -0.5}};
  CornerSquares out;
  for (int q = 0; q < 4; ++q) {
    const auto px =
        pixel_from_plane(c, {at_mm.x + offsets[q].x * s, at_mm.y + offsets[q].y * s, 0.0});
    if (!px) return std::nullopt;
    out.centres[size_t(q)] = *px;
  }
  out.square_px = 1e9;
  for (int q = 0; q < 4; ++q)
    out.square_px = std::min(out.square_px,
                             cv::norm(out.centres[size_t(q)] - out.centres[size_t((q + 1) % 4)]));
  return out;
}

// Calibrated inner corner k (plane order) in the plane frame: origin at the squares' outer corner.
cv::Point2d corner_in_plane(const PlaneCalibration& c, size_t k) {
  const int nx = c.corners_along_x;
  return {double(int(k) % nx + 1) * c.board.square_mm, double(int(k) / nx + 1) * c.board.square_mm};
}

// Signed contrast of the checker pattern around a corner (diagonal pair (+x+y, -x-y) minus the
// other pair), 0 where the four squares do not alternate.
double checker_contrast(const cv::Mat& gray, const CornerSquares& sq, double min_contrast) {
  const int r = std::clamp(int(0.15 * sq.square_px), 1, 10);
  double v[4];
  for (int q = 0; q < 4; ++q) {
    v[q] = patch_mean(gray, sq.centres[size_t(q)], r);
    if (v[q] < 0) return 0;
  }
  const double diff = 0.5 * ((v[0] + v[2]) - (v[1] + v[3]));
  if (std::abs(diff) < min_contrast) return 0;
  if (std::abs(v[0] - v[2]) > 0.5 * std::abs(diff) || std::abs(v[1] - v[3]) > 0.5 * std::abs(diff))
    return 0;
  return diff;
}

struct LocalLook {
  std::vector<double> shifts_px;  // of the corners seen at their calibrated place
};

// The corners whose four squares alternate at the calibrated place, with one polarity for the
// whole board (the board's pattern), refined by cornerSubPix from there.
LocalLook look_at_calibrated_corners(const cv::Mat& gray, const PlaneCalibration& c,
                                     const BackgroundCheckOptions& o) {
  const int nx = c.corners_along_x;
  std::vector<cv::Point2f> seen;
  std::vector<int> polarity;
  double min_square_px = 1e9;
  for (size_t k = 0; k < c.corners_in_image.size(); ++k) {
    const auto sq = squares_at(c, corner_in_plane(c, k));
    if (!sq) continue;
    const double contrast = checker_contrast(gray, *sq, o.min_contrast_levels);
    if (contrast == 0) continue;
    const int parity = (int(k) % nx + int(k) / nx) % 2;
    polarity.push_back((contrast > 0) == (parity == 0) ? 1 : -1);
    seen.emplace_back(c.corners_in_image[k]);
    min_square_px = std::min(min_square_px, sq->square_px);
  }
  LocalLook look;
  if (seen.empty()) return look;
  int votes = 0;
  for (int p : polarity) votes += p;
  const int board_polarity = votes >= 0 ? 1 : -1;
  std::vector<cv::Point2f> kept, refined;
  for (size_t i = 0; i < seen.size(); ++i)
    if (polarity[i] == board_polarity) kept.push_back(seen[i]);
  refined = kept;
  const int half = std::clamp(int(min_square_px * 0.25), 2, 15);
  cv::cornerSubPix(gray, refined, cv::Size(half, half), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 0.01));
  for (size_t i = 0; i < kept.size(); ++i) look.shifts_px.push_back(cv::norm(refined[i] - kept[i]));
  return look;
}

// Whether the checker pattern goes on past the calibrated squares on some side: the squares'
// outer edge lines then show alternating squares on both sides, as an inner line does. The mark
// of a board moved by a whole number of squares, which leaves every inner corner looking in place.
bool pattern_continues_past_the_board(const cv::Mat& gray, const PlaneCalibration& c,
                                      const BackgroundCheckOptions& o) {
  const double s = c.board.square_mm;
  const int nx = c.corners_along_x, ny = c.corners_along_y;
  struct Side {
    cv::Point2d start, step;
    int count;
  };
  const Side sides[4] = {{{0, s}, {0, s}, ny},
                         {{(nx + 1) * s, s}, {0, s}, ny},
                         {{s, 0}, {s, 0}, nx},
                         {{s, (ny + 1) * s}, {s, 0}, nx}};
  for (const Side& side : sides) {
    int alternating = 0;
    for (int k = 0; k < side.count; ++k) {
      const auto sq = squares_at(c, side.start + double(k) * side.step);
      if (sq && checker_contrast(gray, *sq, o.min_contrast_levels) != 0) ++alternating;
    }
    if (alternating >= std::max(2, side.count / 2)) return true;
  }
  return false;
}

// The board found anywhere in the photo against the calibrated one: the largest distance
// between their four extreme corners, over the grid's possible orders.
double extreme_corner_shift(const std::vector<cv::Point2f>& found, const BoardSpec& board,
                            const PlaneCalibration& c) {
  const int n = int(c.corners_in_image.size()), nx = c.corners_along_x;
  const std::array<cv::Point2d, 4> calibrated = {
      c.corners_in_image[0], c.corners_in_image[size_t(nx - 1)], c.corners_in_image[size_t(n - 1)],
      c.corners_in_image[size_t(n - nx)]};
  const int cols = board.inner_cols, m = int(found.size());
  const std::array<cv::Point2d, 4> ext = {
      cv::Point2d(found[0]), cv::Point2d(found[size_t(cols - 1)]),
      cv::Point2d(found[size_t(m - 1)]), cv::Point2d(found[size_t(m - cols)])};
  double best = 1e18;
  for (int start = 0; start < 4; ++start)
    for (int dir : {1, 3}) {
      double worst = 0;
      for (int q = 0; q < 4; ++q)
        worst =
            std::max(worst, cv::norm(calibrated[size_t(q)] - ext[size_t((start + dir * q) % 4)]));
      best = std::min(best, worst);
    }
  return best;
}

// OpenCV's quick test for a checkerboard's pattern (the classic finder's fast check) on a reduced
// copy: a few milliseconds, where the full search of a photo without the board takes about a
// second. The cell's board was calibrated from a photo of this camera, so where it is in view
// its squares are as large as then, and large enough for the reduced copy.
bool board_may_be_in_view(const cv::Mat& gray, const BoardSpec& board) {
  constexpr int kQuickSide = 1280;
  const int side = std::max(gray.cols, gray.rows);
  cv::Mat small = gray;
  if (side > kQuickSide)
    cv::resize(gray, small, cv::Size(), double(kQuickSide) / side, double(kQuickSide) / side,
               cv::INTER_AREA);
  return cv::checkChessboard(small, cv::Size(board.inner_cols, board.inner_rows));
}

}  // namespace

BackgroundCheck check_background(const cv::Mat& bgr, const PlaneCalibration& c,
                                 const BackgroundCheckOptions& o) {
  BackgroundCheck check;
  if (bgr.empty()) {
    check.reason = "the background photo is empty";
    return check;
  }
  if (bgr.size() != c.image_size) {
    check.reason = "the background photo is " + size_text(bgr.size()) +
                   " but the calibration was made on " + size_text(c.image_size) +
                   " images; take it with the calibrated camera at the same resolution";
    return check;
  }
  const size_t n = c.corners_in_image.size();
  if (n < 4 || c.corners_along_x < 2 || n % size_t(c.corners_along_x) != 0) {
    check.reason = "the calibration holds no board corners to compare the background with";
    return check;
  }
  cv::Mat gray = bgr;
  if (bgr.channels() != 1) cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);

  // The corners seen where the calibration put them decide, unless too few are in view.
  const LocalLook look = look_at_calibrated_corners(gray, c, o);
  const double needed = std::max(4.0, o.min_visible_share * double(n));
  if (double(look.shifts_px.size()) >= needed) {
    check.board_checked = true;
    check.corners_compared = int(look.shifts_px.size());
    check.median_shift_px = median(look.shifts_px);
    check.max_shift_px = *std::max_element(look.shifts_px.begin(), look.shifts_px.end());
    check.matches = check.median_shift_px <= o.max_shift_px;
    if (!check.matches) {
      check.reason = moved_sentence(check.median_shift_px);
    } else if (pattern_continues_past_the_board(gray, c, o)) {
      check.matches = false;
      check.reason =
          "the camera or the board moved since calibration: the board's squares in the "
          "background photo are a whole number of squares from where they were calibrated; put "
          "them back, or calibrate again on this photo (camruler plane calibrate EMPTY.jpg ... "
          "--keep-background)";
    }
    return check;
  }
  // Too few corners at their place: the board moved further, or is covered, or is gone.
  if (o.search_whole_photo && board_may_be_in_view(gray, c.board)) {
    BoardSearchOptions quick;
    quick.fall_back = false;
    const BoardSearch search = search_board(gray, c.board, quick);
    if (search.corners) {
      const double shift = extreme_corner_shift(*search.corners, c.board, c);
      check.board_checked = true;
      check.corners_compared = int(search.corners->size());
      check.median_shift_px = check.max_shift_px = shift;
      check.matches = shift <= o.max_shift_px;
      if (!check.matches) check.reason = moved_sentence(shift);
      return check;
    }
  }
  check.matches = true;
  check.reason =
      "the board is not in view in the background photo, so the camera's position could not be "
      "checked against the calibration";
  return check;
}

}  // namespace camruler::plane
