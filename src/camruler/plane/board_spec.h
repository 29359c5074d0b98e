// A checkerboard by its size and the finders that look for it in a photo.
#pragma once

#include <optional>
#include <string>

namespace camruler::plane {

// A checkerboard by its inner corners (OpenCV's convention, as in `camruler calibrate`): a board
// of 9 x 7 squares has 8 x 6 inner corners.
struct BoardSpec {
  int inner_cols = 8;
  int inner_rows = 6;
  double square_mm = 25.0;
  bool valid() const { return inner_cols >= 2 && inner_rows >= 2 && square_mm > 0; }
};

enum class BoardFinder {
  kOpenCvSB,       // cv::findChessboardCornersSB (default: robust, sub-pixel by itself)
  kOpenCvClassic,  // cv::findChessboardCorners + cv::cornerSubPix
  kHough,          // the paper's procedure: Canny, Hough lines, line intersections
};
// "8x6" (or "8X6": inner corners) and the square's size; nullopt unless both make a valid board.
std::optional<BoardSpec> parse_board_spec(const std::string& cols_x_rows, double square_mm);

const char* board_finder_name(BoardFinder finder);  // "sb", "classic", "hough"
std::optional<BoardFinder> parse_board_finder(const std::string& name);

}  // namespace camruler::plane
