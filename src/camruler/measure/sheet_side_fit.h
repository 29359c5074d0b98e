// Sub-pixel sides of a sheet hypothesis: along each side of a coarse quadrilateral, the strongest
// bright-inside step across the side is located to a fraction of a pixel, a robust line is fitted
// through those points (points where objects cover the edge are outliers), and the corners are
// the intersections of consecutive lines, so a covered corner is still found.
//
//   auto fit = fit_quad_sides(luma_image(bgr), bgr, coarse_quad, 8.0);
//   if (fit) use(fit->quad, fit->sides[0].support());
#pragma once

#include "camruler/core/line2d.h"
#include "camruler/measure/sheet_quad.h"

#include <opencv2/core.hpp>

#include <array>
#include <optional>
#include <vector>

namespace camruler::measure {

struct SideSupport {
  Line2d line;
  int samples = 0;         // positions sampled along the side (evenly, 5-95 % of its length)
  int inliers = 0;         // of them, those whose edge point lies on the fitted line
  double rms_px = 0;       // RMS distance of the inliers to the line
  double span = 0;         // extent of the inliers along the side, fraction of its length
  double contrast = 0;     // median luma step inside minus outside across the inliers (0-255)
  double inside_luma = 0;  // median luma just inside the side at the inliers
  // Sagitta of a parabola fitted across the side to the edge points near the line, px: how far
  // the edge bows away from straight (lens distortion), which moves the corners.
  double bow_px = 0;
  // Chromaticity (B, G, R over their sum) just beyond the inliers divided by that just inside,
  // renormalised: the colour of what the sheet lies on relative to the paper, so that the light's
  // own colour (which may change across the photo) cancels. A side that is really an object's
  // edge has the object beyond it, not the table.
  cv::Vec3d outside_chromaticity{1.0 / 3, 1.0 / 3, 1.0 / 3};
  std::vector<cv::Point2d> inlier_points;  // the sub-pixel edge points on the line
  // The side is mostly hidden and was completed from the other three and the reference's shape
  // (sheet_hidden_side.h): the support is that of its visible stub beside a corner.
  bool completed_from_shape = false;
  double support() const { return samples > 0 ? double(inliers) / samples : 0.0; }
};

struct QuadFit {
  ImageQuad quad;  // corner i joins side i-1 and side i; side i runs from corner i to corner i+1
  std::array<SideSupport, 4> sides;
  double inlier_fraction = 0;  // over all four sides
  double rms_px = 0;           // over all inliers
  // Distance from its side within which an edge point counted as on it, px: 1 on a clean photo,
  // more where the photo was smoothed against grain (the points scatter more, the line does not).
  double inlier_band_px = 1.0;
};

// The photo's luma (0.299 R + 0.587 G + 0.114 B) as CV_32FC1, the image the sides are fitted on.
cv::Mat luma_image(const cv::Mat& bgr);

// `gray`: the photo's luma, CV_32FC1 (luma_image). `coarse` must be clockwise as displayed.
// `search_px`: half-width of the window across each side in which the edge is looked for. nullopt
// when a side has too few edge points. `bgr`: the photo `gray` was made from, for the colour beyond
// each side. `blur_sigma_px`: the Gaussian blur `gray` was smoothed with against noise
// (sheet_noise.h); it spreads a step over more pixels, so the smallest slope taken for an edge is
// lowered to match.
std::optional<QuadFit> fit_quad_sides(const cv::Mat& gray, const cv::Mat& bgr,
                                      const ImageQuad& coarse, double search_px,
                                      double blur_sigma_px = 0);

// As fit_quad_sides, with side `hidden_side` (0-3: from corner i to corner i+1 of `coarse`) left
// as it is in `coarse` with no support: for a sheet whose one side is mostly under an object
// (sheet_hidden_side.h completes it).
std::optional<QuadFit> fit_quad_sides_but_one(const cv::Mat& gray, const cv::Mat& bgr,
                                              const ImageQuad& coarse, int hidden_side,
                                              double search_px, double blur_sigma_px = 0);

// Sets each side's outside_chromaticity from the colour beyond and within its inlier points.
void measure_outside_colour(const cv::Mat& bgr, double blur_sigma_px, QuadFit& fit);

// The paper's edge (brighter on the inside) across the line through `p` along `outward`, within
// `search_px` of p, with the levels either side; nullopt where there is no such step.
struct EdgeSample {
  cv::Point2d point;
  double inside = 0, outside = 0;  // luma a little inside and outside the edge
};
std::optional<EdgeSample> paper_edge_near(const cv::Mat& gray, const cv::Point2d& p,
                                          const cv::Point2d& outward, double search_px,
                                          double blur_sigma_px = 0);

}  // namespace camruler::measure
