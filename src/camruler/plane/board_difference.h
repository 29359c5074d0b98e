// Model-free object finding on a calibrated board: objects are what differs from the board's
// predicted appearance. The homography says, for every pixel, which square of the checkerboard
// it shows (or that it straddles a square edge); the brightness of the dark and of the light
// squares is estimated from the photo itself as two smooth fields over the board (robust fits to
// per-square medians, so that uneven light and the squares hidden by objects do not matter);
// a pixel belongs to an object when its colour is far from what its square should show,
// relative to the local light-dark contrast.
#pragma once

#include "camruler/plane/board_calibration.h"

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace camruler::plane {

struct BoardDifferenceOptions {
  double threshold = 0.12;  // colour distance / local light-dark contrast that marks an object
  // Hysteresis: pixels above this weaker ratio belong to an object when they are connected to
  // pixels above `threshold` (a dark side standing over a dark square differs from it by less
  // than the top face does, but by far more than the noise). Raised to weak_noise_factor times
  // the median ratio of the board around the object when the photo is noisier.
  double weak_threshold = 0.04;
  double weak_noise_factor = 3.0;
  double edge_band_px = 1.8;  // near a square edge any mix of dark and light is expected
  int coarse_max_side_px =
      1100;                   // whole-board pass on a reduced copy; objects refined at full size
  double min_area_mm2 = 150;  // smaller differences are noise or dirt
  // Cast shadows on the board (cast_shadow_pixels) are not objects.
  bool remove_shadows = true;
  int max_objects = 64;
};

struct FoundObject {
  cv::Rect box_in_image;           // full-resolution pixels
  cv::Mat mask;                    // CV_8U, box_in_image sized, 255 inside the object
  std::vector<cv::Point> contour;  // outer contour in image pixels
  double area_px = 0;
  bool touches_board_edge = false;  // partly outside the squares area: unreliable
  bool touches_image_border = false;
};

struct BoardDifferenceReport {
  std::vector<FoundObject> objects;
  std::string reason;   // set when nothing could be computed (image size, board out of view)
  double contrast = 0;  // median light-dark difference of the board (0..255)
};

// Photometric model of the board in one photo, reusable for object refinement.
struct BoardAppearance {
  // Quadratic fields over the plane (mm) per BGR channel: value = c . (1, x, y, x^2, xy, y^2).
  cv::Matx<double, 3, 6> dark, light;
  int dark_parity = 0;  // square (a, b) of the plane frame is dark when (a + b) % 2 == dark_parity
  cv::Vec3d dark_at(const cv::Point2d& p_mm) const;
  cv::Vec3d light_at(const cv::Point2d& p_mm) const;
};

std::optional<BoardAppearance> estimate_board_appearance(const PlaneCalibration& calibration,
                                                         const cv::Mat& bgr);

// Per pixel of a difference map: whether it could be the board in a cast shadow.
struct ShadowEvidence {
  enum Square : uint8_t { kDark = 0, kLight = 1, kEdge = 2, kOutside = 3 };
  cv::Mat log_gain;  // CV_32F: log of the darkening where a square shows darkened, else NaN
  cv::Mat square;    // CV_8U Square: what the pixel should show
};

// Difference ratio per pixel (CV_32F) over `roi` (full-resolution pixels), sampled every
// 1/scale pixels; pixels outside the squares area get -1. With `shadow`, also the evidence
// for cast shadows at the same pixels.
cv::Mat board_difference_map(const PlaneCalibration& calibration, const BoardAppearance& model,
                             const cv::Mat& bgr, const cv::Rect& roi, double scale,
                             double edge_band_px, ShadowEvidence* shadow = nullptr);

// The pixels of a difference map that show the board in a cast shadow (CV_8U, 255): darkened by
// about the same factor on the dark squares and on the light ones around them (within
// window_px), which an object's own surface, hiding the squares, is not. band_px: half the
// width of the squares' edge bands, which carry no evidence, in map pixels.
cv::Mat cast_shadow_pixels(const ShadowEvidence& evidence, int window_px, int band_px);

BoardDifferenceReport find_objects_on_board(const PlaneCalibration& calibration, const cv::Mat& bgr,
                                            const BoardDifferenceOptions& options);

// The object mask inside a given box (a detector's), by the same difference test: its largest
// connected part. Empty mask when nothing differs there.
// Mask steps shared by the object finders (board_difference, background_difference).

// Largest connected part of a binary mask (CV_8U), holes filled, written back into `mask`; its
// outer contour (mask pixels). Empty when the mask is empty.
std::vector<cv::Point> largest_filled_part(cv::Mat& mask);

// Median of the pixels of a difference map (CV_32F, >= 0 counted) not marked in `object` and at
// least gap_px from it: the photo's noise level around an object; `fallback` when too few.
double median_level_away_from(const cv::Mat& diff, const cv::Mat& object, int gap_px,
                              double fallback);

// Hysteresis (as in Canny's edge detector): `strong` (CV_8U) plus the connected parts of
// (diff > low) that contain a strong pixel. Isolated weak pixels are opened away first so that
// noise does not bridge objects, and only whole weak regions (opened with a ring_px disc) are
// added, so that the thin weak ring blur leaves around every strong region does not move outlines.
cv::Mat hysteresis_regions(const cv::Mat& diff, const cv::Mat& strong, double low, int ring_px);

FoundObject object_in_box(const PlaneCalibration& calibration, const BoardAppearance& model,
                          const cv::Mat& bgr, const cv::Rect& box,
                          const BoardDifferenceOptions& options);

}  // namespace camruler::plane
