// Generated work-plane scenes for M-Calib localization (issue 6): a checkerboard lying on the
// plane, boxes of known size and pose standing on it, and a camera tilted so that their sides
// show. Rendered by ray casting (exact geometry, supersampled), with Lambertian shading from one
// directional light plus ambient light, an illumination gradient, optics blur and sensor noise.
// Self-contained (does not use scene.h's renderer) so that its ground truth is exact by
// construction.
//
//   auto spec = camruler::synth::random_workplane_scene({}, 7);
//   auto empty = camruler::synth::render_workplane(spec, false);  // calibration photo
//   auto scene = camruler::synth::render_workplane(spec, true);   // photo with the boxes
//
// Board frame (world): origin at the corner of the checkerboard's squares, x along
// board_squares_x, y along board_squares_y, z up (towards the camera), mm. Inner corner (i, j),
// in OpenCV's grid order with board_squares_x - 1 corners per row, lies at ((i+1)s, (j+1)s, 0).
#pragma once

#include "camruler/core/rigid3d.h"

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

namespace camruler::synth {

struct WorkplaneCamera {
  int width = 1600, height = 1200;
  double f_px = 1500;  // principal point at the image centre, square pixels, no distortion
  Rigid3d cam_from_board{cv::Matx33d::eye(), {0, 0, 500}};

  cv::Matx33d intrinsics() const;
  std::optional<cv::Point2d> project(const cv::Point3d& point_in_board) const;
  cv::Point3d center_in_board() const;
  double tilt_deg() const;  // optical axis from straight down
};

// A camera at `eye` looking at `target` (board frame), image x roughly along the board's
// horizontal, rolled by roll_rad about the optical axis.
WorkplaneCamera look_at_board(const cv::Point3d& eye, const cv::Point3d& target, double roll_rad,
                              double f_px, int width, int height);

struct WorkplaneBox {
  cv::Point2d center_in_board{150, 110};  // footprint centre
  double yaw_rad = 0;                     // length axis from the board's x axis
  double length_mm = 60, width_mm = 40, height_mm = 30;
  cv::Vec3d bgr{70, 110, 170};  // albedo, 0..255
};

struct WorkplaneSceneSpec {
  WorkplaneCamera camera;
  int board_squares_x = 12, board_squares_y = 9;
  double square_mm = 25;
  double margin_mm = 20;  // white border of the printed board around the squares
  std::vector<WorkplaneBox> boxes;
  cv::Vec3d light_dir_in_board{0.3, -0.2, 1.0};  // towards the light
  double ambient = 0.5;                          // share of light that reaches every surface
  double light_gradient = 0.15;  // brightness change across the image (vignetting, uneven light)
  bool cast_shadows = false;
  double noise_sigma = 2.0;  // 0..255 levels
  double blur_sigma_px = 0.6;
  int supersample = 2;  // rays per pixel along each axis
  uint64_t seed = 1;
};

struct WorkplaneBoxTruth {
  WorkplaneBox box;
  cv::Point2d center_in_image;  // projection of the footprint centre (px)
  bool fully_visible = true;
};

struct WorkplaneScene {
  cv::Mat bgr;                           // CV_8UC3
  std::vector<WorkplaneBoxTruth> boxes;  // empty when rendered without boxes
  // Extreme inner corners in grid order (0,0), (cols-1,0), (cols-1,rows-1), (0,rows-1), px.
  std::array<cv::Point2d, 4> grid_corners_in_image;
  cv::Matx33d intrinsics;
  double tilt_deg = 0;
};

WorkplaneScene render_workplane(const WorkplaneSceneSpec& spec, bool with_boxes = true);

struct RandomWorkplaneOptions {
  int width = 1600, height = 1200;
  double f_px = 1500;
  double min_tilt_deg = 15, max_tilt_deg = 40;
  int min_boxes = 1, max_boxes = 3;
  double min_height_mm = 10, max_height_mm = 60;
  double min_side_mm = 30, max_side_mm = 70;
  int board_squares_x = 12, board_squares_y = 9;
  double square_mm = 25;
  bool cast_shadows = false;
  double noise_sigma = 2.0;
  // Boxes on the table beside the board instead of on its squares (a robot cell whose parts lie
  // around the board); the camera stands further back so that the table around it is in view.
  bool beside_board = false;
};

// A random valid scene: whole board in view, boxes on the board (or beside it), their images
// apart and inside the board's image (or the image).
WorkplaneSceneSpec random_workplane_scene(const RandomWorkplaneOptions& options, uint64_t seed);

// The empty cell (no boxes) rendered under other light than `spec`: another gradient and ambient
// share, its own sensor noise, then another exposure and white balance (a lamp, daylight, auto
// exposure), all drawn from `seed`.
cv::Mat render_empty_under_other_light(const WorkplaneSceneSpec& spec, uint64_t seed);

// The eight corners of a box (bottom 0..3 then top 4..7, counter-clockwise seen from above).
std::array<cv::Point3d, 8> box_corners_in_board(const WorkplaneBox& box);

}  // namespace camruler::synth
