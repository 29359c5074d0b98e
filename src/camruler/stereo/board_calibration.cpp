#include "camruler/stereo/board_calibration.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

namespace camruler::stereo {

std::vector<cv::Point3f> BoardSpec::corners_in_board() const {
  std::vector<cv::Point3f> corners;
  corners.reserve(size_t(inner_corners.area()));
  for (int row = 0; row < inner_corners.height; ++row)
    for (int col = 0; col < inner_corners.width; ++col)
      corners.emplace_back(float(col * square_mm), float(row * square_mm), 0.f);
  return corners;
}

std::optional<std::vector<cv::Point2f>> find_board_corners(const cv::Mat& image,
                                                           const BoardSpec& board) {
  if (image.empty()) return std::nullopt;
  cv::Mat gray;
  if (image.channels() == 3)
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 4)
    cv::cvtColor(image, gray, cv::COLOR_BGRA2GRAY);
  else
    gray = image;
  std::vector<cv::Point2f> corners;
  const int flags = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE;
  if (!cv::findChessboardCorners(gray, board.inner_corners, corners, flags)) return std::nullopt;
  // The refinement window must stay inside one square: a quarter of the smallest corner spacing.
  double spacing = 1e9;
  for (int row = 0; row < board.inner_corners.height; ++row)
    for (int col = 0; col + 1 < board.inner_corners.width; ++col) {
      const int i = row * board.inner_corners.width + col;
      spacing = std::min(spacing, double(cv::norm(corners[size_t(i)] - corners[size_t(i + 1)])));
    }
  const int win = std::clamp(int(spacing / 4), 2, 11);
  cv::cornerSubPix(gray, corners, cv::Size(win, win), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 0.001));
  return corners;
}

namespace {

double view_rms(const std::vector<cv::Point3f>& object, const std::vector<cv::Point2f>& image,
                const cv::Mat& rvec, const cv::Mat& tvec, const cv::Mat& camera_matrix,
                const cv::Mat& distortion) {
  std::vector<cv::Point2f> projected;
  cv::projectPoints(object, rvec, tvec, camera_matrix, distortion, projected);
  double sum = 0;
  for (size_t i = 0; i < image.size(); ++i) {
    const cv::Point2f e = projected[i] - image[i];
    sum += e.dot(e);
  }
  return std::sqrt(sum / double(image.size()));
}

double coverage_of(const std::vector<std::vector<cv::Point2f>>& views, cv::Size size) {
  constexpr int kCols = 8, kRows = 6;
  std::vector<bool> hit(kCols * kRows, false);
  for (const auto& view : views)
    for (const cv::Point2f& p : view) {
      const int c = std::clamp(int(p.x / size.width * kCols), 0, kCols - 1);
      const int r = std::clamp(int(p.y / size.height * kRows), 0, kRows - 1);
      hit[size_t(r * kCols + c)] = true;
    }
  return double(std::count(hit.begin(), hit.end(), true)) / double(hit.size());
}

std::vector<int> views_worth_dropping(const std::vector<double>& errors,
                                      const CalibrationOptions& options) {
  if (errors.empty()) return {};
  std::vector<double> sorted = errors;
  std::nth_element(sorted.begin(), sorted.begin() + long(sorted.size() / 2), sorted.end());
  const double median = sorted[sorted.size() / 2];
  std::vector<int> drop;
  for (size_t i = 0; i < errors.size(); ++i)
    if (errors[i] > options.drop_view_factor * median && errors[i] > options.drop_view_min_px)
      drop.push_back(int(i));
  std::sort(drop.begin(), drop.end(),
            [&](int a, int b) { return errors[size_t(a)] > errors[size_t(b)]; });
  return drop;
}

std::string format_px(double v) {
  std::ostringstream out;
  out.precision(3);
  out << v;
  return out.str();
}

std::optional<std::string> check_views(const std::vector<std::vector<cv::Point2f>>& views,
                                       cv::Size image_size, const BoardSpec& board,
                                       const CalibrationOptions& options) {
  if (int(views.size()) < options.min_views)
    return "only " + std::to_string(views.size()) +
           " view(s) with the whole board found; at least " + std::to_string(options.min_views) +
           " are needed";
  if (image_size.width <= 0 || image_size.height <= 0) return std::string("image size is empty");
  if (board.inner_corners.width < 2 || board.inner_corners.height < 2 || board.square_mm <= 0)
    return std::string("the board needs at least 2x2 inner corners and a positive square size");
  for (const auto& view : views)
    if (int(view.size()) != board.inner_corners.area())
      return std::string("a view has a different number of corners than the board");
  return std::nullopt;
}

}  // namespace

CameraCalibrationReport calibrate_camera(const std::vector<std::vector<cv::Point2f>>& views,
                                         cv::Size image_size, const BoardSpec& board,
                                         const CalibrationOptions& options) {
  CameraCalibrationReport report;
  if (auto problem = check_views(views, image_size, board, options)) {
    report.reason = *problem;
    return report;
  }
  const std::vector<std::vector<cv::Point3f>> object(views.size(), board.corners_in_board());
  cv::Mat camera_matrix = cv::Mat::eye(3, 3, CV_64F), distortion = cv::Mat::zeros(1, 5, CV_64F);
  std::vector<cv::Mat> rvecs, tvecs;
  double rms = 0;
  try {
    rms = cv::calibrateCamera(object, views, image_size, camera_matrix, distortion, rvecs, tvecs,
                              options.distortion_flags);
  } catch (const cv::Exception& e) {
    report.reason = std::string("calibration failed: ") + e.err;
    return report;
  }
  if (!std::isfinite(rms)) {
    report.reason = "calibration did not converge";
    return report;
  }
  report.calibration.intrinsics = {cv::Matx33d(camera_matrix), distortion.reshape(1, 1),
                                   image_size};
  report.calibration.rms_px = rms;
  for (size_t i = 0; i < views.size(); ++i)
    report.view_rms_px.push_back(
        view_rms(object[i], views[i], rvecs[i], tvecs[i], camera_matrix, distortion));
  report.coverage = coverage_of(views, image_size);
  report.views_to_drop = views_worth_dropping(report.view_rms_px, options);
  if (report.coverage < options.min_coverage)
    report.warnings.push_back(
        "the board covered only " + std::to_string(int(report.coverage * 100)) +
        "% of the image; add views with the board near the edges and corners");
  for (int i : report.views_to_drop)
    report.warnings.push_back("view " + std::to_string(i + 1) + " has error " +
                              format_px(report.view_rms_px[size_t(i)]) +
                              " px, far above the others; consider dropping it");
  if (views.size() < 10)
    report.warnings.push_back("only " + std::to_string(views.size()) +
                              " views; 15 to 25 at varied tilts give a steadier calibration");
  report.ok = true;
  return report;
}

void compute_rectification(StereoCalibration& c, double alpha) {
  cv::stereoRectify(c.left_camera_matrix, c.left_distortion, c.right_camera_matrix,
                    c.right_distortion, c.image_size, c.rotation_right_from_left,
                    c.translation_right_from_left, c.left_rectification, c.right_rectification,
                    c.left_projection, c.right_projection, c.disparity_to_depth,
                    cv::CALIB_ZERO_DISPARITY, alpha, c.image_size);
}

StereoCalibrationReport calibrate_stereo(const std::vector<std::vector<cv::Point2f>>& left_views,
                                         const std::vector<std::vector<cv::Point2f>>& right_views,
                                         cv::Size image_size, const BoardSpec& board,
                                         const CalibrationOptions& options) {
  StereoCalibrationReport report;
  if (left_views.size() != right_views.size()) {
    report.reason = "the left and right cameras have different numbers of views";
    return report;
  }
  report.left = calibrate_camera(left_views, image_size, board, options);
  if (!report.left.ok) {
    report.reason = "left camera: " + report.left.reason;
    return report;
  }
  report.right = calibrate_camera(right_views, image_size, board, options);
  if (!report.right.ok) {
    report.reason = "right camera: " + report.right.reason;
    return report;
  }
  StereoCalibration& c = report.calibration;
  c.image_size = image_size;
  c.left_camera_matrix = cv::Mat(report.left.calibration.intrinsics.camera_matrix, true);
  c.left_distortion = cv::Mat(report.left.calibration.intrinsics.distortion, true).reshape(1, 1);
  c.right_camera_matrix = cv::Mat(report.right.calibration.intrinsics.camera_matrix, true);
  c.right_distortion = cv::Mat(report.right.calibration.intrinsics.distortion, true).reshape(1, 1);
  const std::vector<std::vector<cv::Point3f>> object(left_views.size(), board.corners_in_board());
  cv::Mat per_view;
  double rms = 0;
  try {
    rms = cv::stereoCalibrate(
        object, left_views, right_views, c.left_camera_matrix, c.left_distortion,
        c.right_camera_matrix, c.right_distortion, image_size, c.rotation_right_from_left,
        c.translation_right_from_left, c.essential, c.fundamental, per_view,
        cv::CALIB_USE_INTRINSIC_GUESS | options.distortion_flags,
        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-6));
  } catch (const cv::Exception& e) {
    report.reason = std::string("stereo calibration failed: ") + e.err;
    return report;
  }
  if (!std::isfinite(rms)) {
    report.reason = "stereo calibration did not converge";
    return report;
  }
  c.rms_left_px = report.left.calibration.rms_px;
  c.rms_right_px = report.right.calibration.rms_px;
  c.rms_pair_px = rms;
  per_view.convertTo(per_view, CV_64F);
  std::vector<double> combined;
  for (int i = 0; i < per_view.rows; ++i) {
    const double l = per_view.at<double>(i, 0), r = per_view.at<double>(i, 1);
    report.view_rms_left_px.push_back(l);
    report.view_rms_right_px.push_back(r);
    combined.push_back(std::sqrt((l * l + r * r) / 2));
  }
  report.views_to_drop = views_worth_dropping(combined, options);
  report.warnings = report.left.warnings;
  for (auto& w : report.warnings) w = "left camera: " + w;
  for (const auto& w : report.right.warnings) report.warnings.push_back("right camera: " + w);
  for (int i : report.views_to_drop)
    report.warnings.push_back("pair " + std::to_string(i + 1) + " has joint error " +
                              format_px(combined[size_t(i)]) +
                              " px, far above the others; consider dropping it");
  compute_rectification(c, options.rectify_alpha);
  report.ok = true;
  return report;
}

}  // namespace camruler::stereo
