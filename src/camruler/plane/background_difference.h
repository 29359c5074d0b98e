// Model-free object finding against a photo of the empty cell: with a fixed camera, objects are
// what differs from that photo, anywhere in the image that shows the calibrated plane (on the
// board or off it, on any table texture).
//
//   auto found = camruler::plane::find_objects_against_background(cal, bgr, empty_bgr, {});
//   if (!found.reason.empty()) complain(found.reason);
//   for (const auto& o : found.objects) use(o.mask, o.box_in_image);
//
// The light may change between the two photos (exposure, white balance, a lamp, daylight): it is
// modelled per BGR channel as photo = gain * empty + offset, gain a quadratic and offset a linear
// field over the image, fitted robustly (objects and shadows are outliers), as the board finder
// models its squares' brightness. What is left is compared with the photo's own noise (measured
// per channel and brightness, so sensor noise and JPEG set the scale, not a fixed level). A cast
// shadow is the empty cell darkened by one factor with its colour kept: such pixels are not
// objects (the board finder's shadow model, with the empty photo in place of the squares).
#pragma once

#include "camruler/plane/board_calibration.h"
#include "camruler/plane/board_difference.h"

#include <opencv2/core.hpp>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace camruler::plane {

struct BackgroundDifferenceOptions {
  // Difference in noise units (the root mean square over the channels of residual / the
  // channel's noise at that brightness): above `threshold` a pixel is an object; above
  // `weak_threshold` when connected to such pixels (hysteresis).
  double threshold = 5.0;
  double weak_threshold = 2.5;
  // A strong pixel must also differ by this much (colour distance, levels 0..255): noise
  // estimates on very clean photos are tiny, and a fraction of a level is no object.
  double min_difference = 10.0;
  int coarse_max_side_px =
      1000;                   // whole-image pass on a reduced copy; objects refined at full size
  double min_area_mm2 = 150;  // smaller differences (on the plane) are noise or dirt
  bool remove_shadows =
      true;  // cast shadows (the empty cell darkened, colour kept) are not objects
  // Pixels whose ray meets the plane further than this from the board are not searched (near the
  // horizon a pixel covers metres of the plane).
  double max_distance_from_board_mm = 3000;
  int max_objects = 64;
};

// photo ~ gain(p) * empty + offset(p) per BGR channel, p = pixel / image size - 0.5.
struct LightingChange {
  cv::Size image_size;
  cv::Matx<double, 3, 6> gain = cv::Matx<double, 3, 6>::zeros();    // (1, x, y, x^2, xy, y^2)
  cv::Matx<double, 3, 3> offset = cv::Matx<double, 3, 3>::zeros();  // (1, x, y)
  double inlier_share = 0;  // share of the plane's sampled pixels the fit explains
  cv::Vec3d gain_at(const cv::Point2d& pixel) const;
  cv::Vec3d offset_at(const cv::Point2d& pixel) const;
};

// Noise of the residual (photo - predicted) per channel as a function of the predicted level:
// sigma[c][b] for levels [32 b, 32 b + 32); never below 0.5.
struct ResidualNoise {
  std::array<std::array<float, 8>, 3> sigma{};
  float at(int channel, double level) const;
};

// Robust fit over `plane_mask` (CV_8U, same size as the photos, 255 where searched); nullopt when
// too few pixels are usable. Both photos CV_8UC3 of the same size.
std::optional<LightingChange> estimate_lighting_change(const cv::Mat& bgr, const cv::Mat& empty,
                                                       const cv::Mat& plane_mask);

// Pixels (CV_8U, 255) whose ray meets the calibrated plane in front of the camera within
// max_distance_mm of the board's centre.
cv::Mat plane_pixels(const PlaneCalibration& calibration, cv::Size image_size,
                     double max_distance_mm);

struct BackgroundDifferenceReport {
  std::vector<FoundObject> objects;
  std::string reason;  // set when nothing could be computed (sizes, another cell)
  // The photo equals the empty cell's photo (within a level): nothing can differ.
  bool same_as_background = false;
  std::optional<LightingChange> lighting;
};

BackgroundDifferenceReport find_objects_against_background(
    const PlaneCalibration& calibration, const cv::Mat& bgr, const cv::Mat& empty,
    const BackgroundDifferenceOptions& options);

}  // namespace camruler::plane
