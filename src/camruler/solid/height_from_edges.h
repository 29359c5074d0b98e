// Height of a box from its two edges, with the camera pose: the height-aware counterpart of
// M-Calib's Algorithm 2. Every point of the upper edge E_u lies on the top face's rim at the
// box's height h; the point of the plane vertically below it (the top face brought down from h
// by the pose) lies on the lower edge E_l. For each candidate h this predicts where every E_u
// point's foot appears in the image, and h is the one whose feet lie closest to E_l.
//
//   auto h = camruler::solid::height_from_edges(camera, upper, lower, {});
//   if (h) use(h->height_mm);
//
// Unlike a uniform image shift (Algorithm 2), the foot of each point moves along its own
// vertical's image, as perspective makes it, so one number fits the whole edge; and the
// direction is fixed by the pose, so a shift cannot slide along an edge parallel to E_l.
#pragma once

#include "camruler/solid/posed_camera.h"

#include <opencv2/core.hpp>

#include <optional>
#include <vector>

namespace camruler::solid {

struct EdgeHeightOptions {
  double max_height_mm = 300;  // searched from 0 up to this
  double coarse_step_mm = 1.0;
  double tolerance_mm = 0.02;  // final bracket of the fine search
  double cap_px = 6.0;         // a foot's distance to E_l counts at most this much (robust)
  int max_points = 200;        // E_u is subsampled evenly to at most this many points
};

struct EdgeHeight {
  double height_mm = 0;
  double mean_distance_px = 0;  // mean capped distance of the feet to E_l at that height
  int points = 0;               // E_u points used
};

// nullopt with fewer than 5 points on either edge, or when no height in (0, max_height_mm]
// brings the feet within cap_px of E_l on average.
std::optional<EdgeHeight> height_from_edges(const PosedCamera& camera,
                                            const std::vector<cv::Point2d>& upper_edge,
                                            const std::vector<cv::Point2d>& lower_edge,
                                            const EdgeHeightOptions& options);

}  // namespace camruler::solid
