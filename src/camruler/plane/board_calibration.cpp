#include "camruler/plane/board_calibration.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace camruler::plane {

const char* origin_corner_name(OriginCorner corner) {
  switch (corner) {
    case OriginCorner::kTopLeft:
      return "tl";
    case OriginCorner::kTopRight:
      return "tr";
    case OriginCorner::kBottomRight:
      return "br";
    case OriginCorner::kBottomLeft:
      return "bl";
  }
  return "tl";
}

std::optional<OriginCorner> parse_origin_corner(const std::string& name) {
  for (OriginCorner c : {OriginCorner::kTopLeft, OriginCorner::kTopRight,
                         OriginCorner::kBottomRight, OriginCorner::kBottomLeft}) {
    if (name == origin_corner_name(c)) return c;
  }
  return std::nullopt;
}

BoardFrame board_frame_from_grid(const std::array<cv::Point2d, 4>& c, const BoardSpec& board,
                                 OriginCorner origin, bool x_clockwise) {
  // Grid positions of the four extreme corners, in cyclic order around the grid.
  const std::array<cv::Point2d, 4> grid = {cv::Point2d(0, 0), cv::Point2d(board.inner_cols - 1, 0),
                                           cv::Point2d(board.inner_cols - 1, board.inner_rows - 1),
                                           cv::Point2d(0, board.inner_rows - 1)};
  // Origin: the extreme corner furthest towards the chosen image corner.
  const cv::Point2d toward[] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  const cv::Point2d dir = toward[int(origin)];
  int o = 0;
  for (int k = 1; k < 4; ++k)
    if (c[k].dot(dir) > c[o].dot(dir)) o = k;
  // Image y points down, so a positive shoelace sum means the cycle runs clockwise on screen.
  double area2 = 0;
  for (int k = 0; k < 4; ++k) area2 += c[k].x * c[(k + 1) % 4].y - c[(k + 1) % 4].x * c[k].y;
  const bool cycle_clockwise = area2 > 0;
  const int next = (o + 1) % 4, prev = (o + 3) % 4;
  const int x_end = (cycle_clockwise == x_clockwise) ? next : prev;
  const int y_end = x_end == next ? prev : next;
  const cv::Point2d ex = grid[x_end] - grid[o], ey = grid[y_end] - grid[o];
  const double nx = std::abs(ex.x) + std::abs(ex.y), ny = std::abs(ey.x) + std::abs(ey.y);
  const cv::Point2d ux = ex / nx, uy = ey / ny;  // unit grid steps along plane x and y
  // Inner corner (i,j): u = ux.(g - g_o) steps along x; plane x = (u + 1) * square.
  const double s = board.square_mm;
  BoardFrame frame;
  frame.plane_from_grid = cv::Matx23d(s * ux.x, s * ux.y, s * (1 - ux.dot(grid[o])),  //
                                      s * uy.x, s * uy.y, s * (1 - uy.dot(grid[o])));
  frame.corners_along_x = int(nx) + 1;
  frame.corners_along_y = int(ny) + 1;
  frame.origin_grid_corner = o;
  return frame;
}

std::optional<double> focal_from_homography(const cv::Matx33d& image_from_plane,
                                            const cv::Point2d& pp) {
  const cv::Matx33d shift(1, 0, -pp.x, 0, 1, -pp.y, 0, 0, 1);
  cv::Matx33d h = shift * image_from_plane;
  h *= 1.0 / cv::norm(h);
  // With K = diag(f, f, 1): h1' W h2 = 0 and h1' W h1 = h2' W h2, W = diag(1/f^2, 1/f^2, 1);
  // each is a * w + b = 0 in w = 1/f^2.
  const double a1 = h(0, 0) * h(0, 1) + h(1, 0) * h(1, 1), b1 = h(2, 0) * h(2, 1);
  const double a2 = h(0, 0) * h(0, 0) + h(1, 0) * h(1, 0) - h(0, 1) * h(0, 1) - h(1, 1) * h(1, 1);
  const double b2 = h(2, 0) * h(2, 0) - h(2, 1) * h(2, 1);
  const double den = a1 * a1 + a2 * a2;
  if (den < 1e-18) return std::nullopt;
  const double w = -(a1 * b1 + a2 * b2) / den;
  if (!(w > 0)) return std::nullopt;
  const double f = 1.0 / std::sqrt(w);
  // Straight-on views make b1, b2 vanish and f meaningless: require a definite perspective.
  if (std::abs(b1) + std::abs(b2) < 1e-12 || f > 1e6) return std::nullopt;
  return f;
}

std::optional<CameraPose> pose_from_homography(const cv::Matx33d& image_from_plane,
                                               const cv::Matx33d& k) {
  const cv::Matx33d m = k.inv() * image_from_plane;
  cv::Vec3d h1(m(0, 0), m(1, 0), m(2, 0)), h2(m(0, 1), m(1, 1), m(2, 1)),
      h3(m(0, 2), m(1, 2), m(2, 2));
  const double n = 0.5 * (cv::norm(h1) + cv::norm(h2));
  if (n < 1e-15) return std::nullopt;
  double lambda = 1.0 / n;
  if (h3[2] * lambda < 0) lambda = -lambda;  // plane origin in front of the camera
  const cv::Vec3d r1 = h1 * lambda, r2 = h2 * lambda, r3 = r1.cross(r2);
  cv::Matx33d r(r1[0], r2[0], r3[0], r1[1], r2[1], r3[1], r1[2], r2[2], r3[2]);
  cv::SVD svd(r);  // nearest rotation
  cv::Mat rot = svd.u * svd.vt;
  if (cv::determinant(rot) < 0) return std::nullopt;
  CameraPose pose;
  pose.cam_from_plane.rotation = cv::Matx33d(rot);
  pose.cam_from_plane.translation = h3 * lambda;
  pose.intrinsics.camera_matrix = k;
  return pose;
}

namespace {

std::vector<cv::Point2d> undistort(const std::vector<cv::Point2d>& px, const CameraPose* pose) {
  if (!pose || pose->intrinsics.distortion.empty()) return px;
  std::vector<cv::Point2d> out;
  cv::undistortPoints(px, out, cv::Mat(pose->intrinsics.camera_matrix), pose->intrinsics.distortion,
                      cv::noArray(), cv::Mat(pose->intrinsics.camera_matrix));
  return out;
}

cv::Point2d apply(const cv::Matx33d& h, const cv::Point2d& p) {
  const cv::Vec3d v = h * cv::Vec3d(p.x, p.y, 1);
  return {v[0] / v[2], v[1] / v[2]};
}

}  // namespace

cv::Point2d plane_from_pixel(const PlaneCalibration& cal, const cv::Point2d& pixel) {
  const CameraPose* pose = cal.pose ? &*cal.pose : nullptr;
  return apply(cal.plane_from_image, undistort({pixel}, pose)[0]);
}

std::optional<cv::Point2d> pixel_from_plane(const PlaneCalibration& cal, const cv::Point3d& p) {
  if (!cal.pose) {
    if (p.z != 0) return std::nullopt;
    return apply(cal.plane_from_image.inv(), {p.x, p.y});
  }
  const CameraPose& pose = *cal.pose;
  const cv::Vec3d cam = pose.cam_from_plane.rotation * cv::Vec3d(p.x, p.y, p.z * cal.up_sign) +
                        pose.cam_from_plane.translation;
  if (cam[2] <= 1e-9) return std::nullopt;
  if (pose.intrinsics.distortion.empty()) {
    const cv::Vec3d q = pose.intrinsics.camera_matrix * cam;
    return cv::Point2d(q[0] / q[2], q[1] / q[2]);
  }
  std::vector<cv::Point3d> object{cv::Point3d(cam[0], cam[1], cam[2])};
  std::vector<cv::Point2d> image;
  cv::projectPoints(object, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0),
                    cv::Mat(pose.intrinsics.camera_matrix), pose.intrinsics.distortion, image);
  return image[0];
}

cv::Point2d plane_from_pixel_ratio(const PlaneCalibration& cal, const cv::Point2d& pixel) {
  return (pixel - cal.origin_in_image) * cal.mm_per_px;
}

BoardCalibrationReport calibrate_board(const cv::Mat& bgr, const BoardSpec& board,
                                       const BoardCalibrationOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  BoardCalibrationReport report;
  auto finish = [&](std::string reason) {
    report.reason = std::move(reason);
    report.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
  };
  if (bgr.empty()) return finish("the image is empty");
  if (!board.valid())
    return finish("the board needs at least 2x2 inner corners and a positive square size");
  if (options.intrinsics && options.intrinsics->image_size.area() > 0 &&
      options.intrinsics->image_size != bgr.size())
    return finish("the intrinsics were calibrated for another image size");
  BoardSearchOptions search_options;
  search_options.first = options.finder;
  search_options.search_max_side_px = options.search_max_side_px;
  search_options.fall_back = options.fall_back;
  search_options.exhaustive = options.exhaustive_search;
  BoardSearch search = search_board(bgr, board, search_options);
  report.attempts = search.attempts;
  const auto& found = search.corners;
  if (!found) {
    std::string tried;
    for (const BoardSearchAttempt& a : search.attempts)
      tried += std::string(tried.empty() ? "" : ", ") + board_finder_name(a.finder) + " at " +
               std::to_string(a.searched_side_px) + " px";
    return finish("no checkerboard with " + std::to_string(board.inner_cols) + "x" +
                  std::to_string(board.inner_rows) + " inner corners was found (tried " + tried +
                  "; check --board, lighting, and that the whole board is visible and not "
                  "covered)");
  }
  const std::vector<cv::Point2f>& grid = *found;
  const int cols = board.inner_cols, rows = board.inner_rows;
  auto at = [&](int i, int j) { return cv::Point2d(grid[size_t(j * cols + i)]); };
  const BoardFrame frame =
      board_frame_from_grid({at(0, 0), at(cols - 1, 0), at(cols - 1, rows - 1), at(0, rows - 1)},
                            board, options.origin, options.x_clockwise);

  PlaneCalibration cal;
  cal.image_size = bgr.size();
  cal.board = board;
  cal.origin = options.origin;
  cal.x_clockwise = options.x_clockwise;
  cal.finder = board_finder_name(search.finder);
  cal.corners_along_x = frame.corners_along_x;
  cal.corners_along_y = frame.corners_along_y;
  cal.board_size_mm = {board.square_mm * (frame.corners_along_x + 1),
                       board.square_mm * (frame.corners_along_y + 1)};

  std::vector<cv::Point2d> image_pts, plane_pts;
  std::vector<cv::Point3d> object_pts;
  image_pts.reserve(grid.size());
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {
      const cv::Vec2d q = frame.plane_from_grid * cv::Vec3d(i, j, 1);
      image_pts.push_back(at(i, j));
      plane_pts.emplace_back(q[0], q[1]);
      object_pts.emplace_back(q[0], q[1], 0);
    }
  // Corners in plane order: by rows of constant plane y, then along x.
  std::vector<size_t> order(image_pts.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    if (std::abs(plane_pts[a].y - plane_pts[b].y) > 1e-6) return plane_pts[a].y < plane_pts[b].y;
    return plane_pts[a].x < plane_pts[b].x;
  });
  for (size_t k : order) cal.corners_in_image.push_back(image_pts[k]);

  std::optional<CameraPose> given;
  if (options.intrinsics) {
    CameraPose pose;
    pose.intrinsics.camera_matrix = options.intrinsics->camera_matrix;
    pose.intrinsics.distortion = options.intrinsics->distortion;
    given = pose;
  }
  const std::vector<cv::Point2d> undistorted = undistort(image_pts, given ? &*given : nullptr);
  cv::Mat h = cv::findHomography(undistorted, plane_pts, 0);
  if (h.empty()) return finish("the board corners do not define a homography");
  cal.plane_from_image = cv::Matx33d(h);
  double sum2 = 0;
  for (size_t k = 0; k < plane_pts.size(); ++k)
    sum2 += std::pow(cv::norm(apply(cal.plane_from_image, undistorted[k]) - plane_pts[k]), 2);
  cal.rms_mm = std::sqrt(sum2 / double(plane_pts.size()));

  // The paper's ratio r: mean board-cell size in mm over its size in pixels; O_r: the origin.
  double px_sum = 0;
  int px_n = 0;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {
      if (i + 1 < cols) px_sum += cv::norm(at(i + 1, j) - at(i, j)), ++px_n;
      if (j + 1 < rows) px_sum += cv::norm(at(i, j + 1) - at(i, j)), ++px_n;
    }
  cal.mm_per_px = board.square_mm / (px_sum / px_n);
  const cv::Matx33d image_from_plane = cal.plane_from_image.inv();
  cal.origin_in_image = apply(image_from_plane, {0, 0});

  if (given) {
    cv::Vec3d rvec, tvec;
    if (cv::solvePnP(object_pts, image_pts, cv::Mat(given->intrinsics.camera_matrix),
                     given->intrinsics.distortion, rvec, tvec, false, cv::SOLVEPNP_ITERATIVE)) {
      cv::Matx33d rot;
      cv::Rodrigues(rvec, rot);
      given->cam_from_plane.rotation = rot;
      given->cam_from_plane.translation = tvec;
      given->from_given_intrinsics = true;
      cal.pose = given;
    }
  } else if (options.estimate_pose_without_intrinsics) {
    const cv::Point2d pp((bgr.cols - 1) * 0.5, (bgr.rows - 1) * 0.5);
    if (auto f = focal_from_homography(image_from_plane, pp)) {
      const cv::Matx33d k(*f, 0, pp.x, 0, *f, pp.y, 0, 0, 1);
      if (auto pose = pose_from_homography(image_from_plane, k)) cal.pose = pose;
    }
  }
  {
    // Orientation of the plane frame on screen: a frame that keeps the image's handedness (x
    // right, y down) has z pointing away from the camera. The pose, when known, decides instead.
    const cv::Point2d o = apply(image_from_plane, {0, 0}), ax = apply(image_from_plane, {1, 0}),
                      ay = apply(image_from_plane, {0, 1});
    const double det = (ax - o).x * (ay - o).y - (ax - o).y * (ay - o).x;
    cal.up_sign = det > 0 ? -1 : 1;
  }
  if (cal.pose) {
    const cv::Matx33d& r = cal.pose->cam_from_plane.rotation;
    const cv::Vec3d center = -(r.t() * cal.pose->cam_from_plane.translation);
    cal.up_sign = center[2] > 0 ? 1 : -1;
    // Optical axis in the plane frame is the third row of R.
    cal.pose->tilt_deg = std::acos(std::min(1.0, std::abs(r(2, 2)))) * 180.0 / CV_PI;
  }
  report.calibration = std::move(cal);
  return finish("");
}

}  // namespace camruler::plane
