// Finding a checkerboard at least as reliably as OpenCV's finders used plainly, and fast when the
// board is easy: the requested finder first on a reduced copy (fast, and enough for most photos),
// then, only when that fails, the other finders and the full-resolution image in turn:
//
//   1. the requested finder on the reduced copy, then the other OpenCV finder on it;
//   2. findChessboardCornersSB on the full-resolution image;
//   3. the Hough-line finder (hough_board_finder.h) on the reduced copy;
//   4. only when `exhaustive`: findChessboardCorners on the full-resolution image.
// At full resolution each OpenCV finder runs with OpenCV's default flags, so the exhaustive
// search finds every board that a plain call of either finds. Without step 4 a photo without
// the board costs a few seconds on a large image; step 4 can cost minutes there (the classic
// finder's quick check passes on a partly covered board, or on texture at high resolution, and
// its search then grows fast with the pixels), so it is for a user who asks for it.
//
// Why each step: the reduced copy bounds the time of an easy photo, but a board that fills only
// a small part of a large image has squares too small to find there; SB fails where a specular
// highlight washes out the dark squares, where the classic finder's adaptive threshold copes;
// the classic finder fails on strong blur or noise, where SB copes; the Hough finder needs only
// the board's straight edges.
//
//   auto search = camruler::plane::search_board(gray, {10, 7, 20.0}, {});
//   if (search.corners) use(*search.corners, board_finder_name(search.finder));
#pragma once

#include "camruler/plane/board_spec.h"

#include <opencv2/core.hpp>

#include <optional>
#include <vector>

namespace camruler::plane {

struct BoardSearchOptions {
  BoardFinder first = BoardFinder::kOpenCvSB;
  int search_max_side_px = 1280;  // longer side of the reduced copy searched first
  // "Full resolution" up to this longer side (12 MP photos are searched whole); larger images
  // are reduced to it, which bounds the memory SB takes.
  int full_max_side_px = 4096;
  bool fall_back = true;    // false: only the first finder, on the reduced copy
  bool exhaustive = false;  // also the classic finder at full resolution (slow, see above)
};

struct BoardSearchAttempt {
  BoardFinder finder = BoardFinder::kOpenCvSB;
  int searched_side_px = 0;  // longer side of the image the finder searched
  bool found = false;
  double seconds = 0;
};

struct BoardSearch {
  // Inner corners in OpenCV's grid order (inner_cols per row), full-resolution pixels, refined.
  std::optional<std::vector<cv::Point2f>> corners;
  BoardFinder finder = BoardFinder::kOpenCvSB;  // the finder that found them
  int searched_side_px = 0;                     // on an image of this longer side
  std::vector<BoardSearchAttempt> attempts;     // in the order tried
};

// Inner corners in OpenCV's grid order (inner_cols per row), nullopt when no board of this size
// is found: one finder, on the image reduced to at most search_max_side_px (corners refined at
// full resolution). Exposed for comparing finders.
std::optional<std::vector<cv::Point2f>> find_board_corners(const cv::Mat& gray,
                                                           const BoardSpec& board,
                                                           BoardFinder finder,
                                                           int search_max_side_px);

// `image`: gray or BGR(A). Stops at the first finder that finds the board.
BoardSearch search_board(const cv::Mat& image, const BoardSpec& board,
                         const BoardSearchOptions& options);

}  // namespace camruler::plane
