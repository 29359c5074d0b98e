// The paper's board finder (M-Calib): Canny edges, Hough lines, two line families, the window of
// lines that forms a checkerboard of the given size, and their intersections as the corners,
// refined with cv::cornerSubPix at full resolution. Offered beside OpenCV's finders so that both
// can be compared (tests/plane/hough_board_finder_test.cpp, `camruler plane calibrate --finder`).
// Assumes a lens without strong distortion (board lines must stay straight).
#pragma once

#include "camruler/plane/board_spec.h"

#include <opencv2/core.hpp>

#include <optional>
#include <vector>

namespace camruler::plane {

// Inner corners in OpenCV's grid order (board.inner_cols per row, full-resolution pixels),
// nullopt when no window of Hough lines forms a board of this size.
std::optional<std::vector<cv::Point2f>> find_board_corners_hough(const cv::Mat& gray,
                                                                 const BoardSpec& board,
                                                                 int search_max_side_px = 1280);

}  // namespace camruler::plane
