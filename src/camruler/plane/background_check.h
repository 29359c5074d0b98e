// Whether a photo of the empty cell (the background that `locate --background` compares photos
// with) was taken by the camera as calibrated: the same image size, and the board, where it is
// still in view, at its calibrated corners within a few pixels. A camera or board that moved
// since calibration makes every plane measurement wrong, so it is refused with a sentence.
//
//   const auto check = camruler::plane::check_background(empty_bgr, calibration, {});
//   if (!check.matches) fail(check.reason);  // "the camera or the board moved since ..."
//
// How: each calibrated corner is tested where the calibration put it (the four squares around
// it alternate dark and light, with one polarity for the whole board; cornerSubPix then gives
// its exact place), and the squares' outer edge lines must not alternate (else the board moved
// by a whole number of squares, which leaves every inner corner looking in place): cheap, a few
// samples per corner. Only where too few corners are in view at their place (moved further,
// covered, or taken away) is the board searched for in the whole photo (SB on the reduced copy,
// the costly step). A board nowhere in view cannot be checked, and the check says so.
#pragma once

#include "camruler/plane/board_calibration.h"

#include <opencv2/core.hpp>

#include <string>

namespace camruler::plane {

struct BackgroundCheckOptions {
  double max_shift_px = 2.0;  // a corner further than this from its calibrated place moved
  // Share of the corners seen at their calibrated place (dark and light squares around them)
  // for the board to count as in view there; the rest may be hidden by objects or shadows.
  double min_visible_share = 0.25;
  double min_contrast_levels = 15;  // between the dark and light squares (0..255 grey levels)
  bool search_whole_photo = true;   // where too few corners are at their place (see above)
};

struct BackgroundCheck {
  bool matches = false;
  std::string reason;  // why not, one sentence; or a note when the board could not be checked
  bool board_checked = false;  // the board was seen, so its corners were compared
  int corners_compared = 0;    // corners seen at (or found near) their calibrated place
  double median_shift_px = 0;  // of those corners from their calibrated place
  double max_shift_px = 0;
};

BackgroundCheck check_background(const cv::Mat& background_bgr, const PlaneCalibration& calibration,
                                 const BackgroundCheckOptions& options = {});

}  // namespace camruler::plane
