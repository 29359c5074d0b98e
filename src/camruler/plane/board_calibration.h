// Work-plane calibration from one image of a checkerboard lying on the plane (M-Calib's board
// step, generalised): the checkerboard's inner corners give the full image-to-plane homography
// (not only the paper's average mm-per-pixel ratio r, which ignores rotation and perspective),
// and, with camera intrinsics, the camera's pose on the plane.
//
//   camruler::plane::BoardSpec board{8, 6, 25.0};   // inner corners, square size
//   auto report = camruler::plane::calibrate_board(bgr, board, {});
//   if (report.calibration) {
//     cv::Point2d p_mm = camruler::plane::plane_from_pixel(*report.calibration, {812, 455});
//   }
//
// Plane frame: origin at the outer corner of the checkerboard's squares nearest the chosen image
// corner (OriginCorner), x along the board edge to the next board corner clockwise on screen (or
// counter-clockwise when x_clockwise is false), y along the other edge, millimetres, z = x cross y.
// With the defaults (top-left, clockwise) x points right and y down on screen, so z points away
// from the camera; `up_sign` in PlaneCalibration says which z sign points towards the camera.
#pragma once

#include "camruler/core/camera_intrinsics.h"
#include "camruler/core/rigid3d.h"
#include "camruler/plane/board_search.h"
#include "camruler/plane/board_spec.h"

#include <opencv2/core.hpp>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace camruler::plane {

enum class OriginCorner { kTopLeft, kTopRight, kBottomRight, kBottomLeft };
const char* origin_corner_name(OriginCorner corner);  // "tl", "tr", "br", "bl"
std::optional<OriginCorner> parse_origin_corner(const std::string& name);

// The camera seen from the board: intrinsics (from `camruler calibrate`, core/camera_intrinsics.h)
// and cam_from_plane (x_cam = R * x_plane + t; t is the plane origin in the camera frame, mm).
struct CameraPose {
  CameraIntrinsics intrinsics;  // image_size left 0x0
  Rigid3d cam_from_plane;
  // true: intrinsics were given; false: focal length estimated from the board's homography with
  // the principal point at the image centre and square pixels (approximate).
  bool from_given_intrinsics = false;
  double tilt_deg = 0;  // camera axis from the plane's normal
};

// The photo of the empty cell kept beside a calibration (`plane calibrate --keep-background`), so
// that later photos can be compared with it and objects found anywhere on the plane, not only on
// the board. The file is named, not copied: its size and a hash of its bytes tell the photo that
// was calibrated from a file since replaced or edited (io::verify_background_file checks them).
struct BackgroundReference {
  // Usable from the current directory: the calibration file stores it relative to its own folder
  // and the reader resolves it against that folder.
  std::string path;
  cv::Size image_size;       // pixels, as loaded (EXIF orientation applied)
  std::string content_hash;  // of the file's bytes, io::file_content_hash's format
};

struct PlaneCalibration {
  cv::Size image_size;
  BoardSpec board;
  OriginCorner origin = OriginCorner::kTopLeft;
  bool x_clockwise = true;
  std::string finder;  // board_finder_name() of the finder that found the board
  cv::Matx33d plane_from_image = cv::Matx33d::eye();  // undistorted px -> plane mm (z = 0)
  double mm_per_px = 0;         // the paper's r: average board-cell mm per pixel
  cv::Point2d origin_in_image;  // the paper's O_r (px)
  cv::Size2d board_size_mm;     // squares area extent along plane x and y
  // Inner corners in the plane frame's order: row by row along +x, rows along +y (px).
  std::vector<cv::Point2d> corners_in_image;
  int corners_along_x = 0, corners_along_y = 0;
  double rms_mm = 0;  // homography fit residual on the plane
  std::optional<CameraPose> pose;
  int up_sign = -1;  // plane z sign pointing towards the camera (+1 or -1)
  std::optional<BackgroundReference> background;  // the empty cell's photo, when kept
};

struct BoardCalibrationOptions {
  BoardFinder finder = BoardFinder::kOpenCvSB;  // tried first
  // When the first finder fails on the reduced copy, try the other finders and the full
  // resolution image before giving up (board_search.h); false: only the first finder.
  bool fall_back = true;
  bool exhaustive_search = false;  // BoardSearchOptions::exhaustive: slow where it fails
  OriginCorner origin = OriginCorner::kTopLeft;
  bool x_clockwise = true;
  // The search runs on a copy reduced to at most this many pixels on its longer side (bounds
  // the classic finder's time on large noisy images); corners are refined at full resolution.
  int search_max_side_px = 1280;
  std::optional<CameraIntrinsics> intrinsics;  // gives the pose; else it is estimated
  bool estimate_pose_without_intrinsics = true;
};

struct BoardCalibrationReport {
  std::optional<PlaneCalibration> calibration;
  std::string reason;  // why there is no calibration (one sentence)
  double seconds = 0;
  std::vector<BoardSearchAttempt> attempts;  // the finders tried, in order
};

BoardCalibrationReport calibrate_board(const cv::Mat& bgr, const BoardSpec& board,
                                       const BoardCalibrationOptions& options);

// The plane frame chosen from the four extreme inner corners, given in grid order
// (0,0), (cols-1,0), (cols-1,rows-1), (0,rows-1): maps grid indices (i, j) of OpenCV's order
// to plane millimetres. Pure; the evaluation uses it to express generated truth in the same frame.
struct BoardFrame {
  cv::Matx23d plane_from_grid;  // (i, j, 1) -> plane mm of inner corner (i, j)
  int corners_along_x = 0, corners_along_y = 0;
  int origin_grid_corner = 0;  // 0..3 in the order above
};
BoardFrame board_frame_from_grid(const std::array<cv::Point2d, 4>& grid_corners_in_image,
                                 const BoardSpec& board, OriginCorner origin, bool x_clockwise);

// Pixel -> plane mm (undistorts with the pose's intrinsics when it has distortion).
cv::Point2d plane_from_pixel(const PlaneCalibration& calibration, const cv::Point2d& pixel);
// Plane point at height z_mm above the plane (towards the camera) -> pixel; needs the pose for
// z != 0 (nullopt without it or behind the camera).
std::optional<cv::Point2d> pixel_from_plane(const PlaneCalibration& calibration,
                                            const cv::Point3d& point_in_plane);
// The paper's mapping P_r = (P - O_r) * r, for comparison only (ignores rotation/perspective).
cv::Point2d plane_from_pixel_ratio(const PlaneCalibration& calibration, const cv::Point2d& pixel);

// Focal length (px) from a plane-to-image homography, principal point given, square pixels
// (Zhang's two constraints, least squares). nullopt when seen nearly straight-on.
std::optional<double> focal_from_homography(const cv::Matx33d& image_from_plane,
                                            const cv::Point2d& principal_point);
// Pose of the plane from its homography and intrinsics; nullopt if degenerate.
std::optional<CameraPose> pose_from_homography(const cv::Matx33d& image_from_plane,
                                               const cv::Matx33d& camera_matrix);

}  // namespace camruler::plane
