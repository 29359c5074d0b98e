#include "camruler/io/plane_calibration_io.h"

#include "camruler/io/calibration_result.h"

#include "camruler/io/calibration_file.h"
#include "camruler/io/file_hash.h"
#include "camruler/io/file_storage_matrix.h"

#include <opencv2/core.hpp>

#include <filesystem>

namespace camruler::io {
namespace {

constexpr const char* kFormat = "camruler-plane-1";
constexpr int kMaxImageSide = 100000;     // pixels: far beyond any camera
constexpr int kMaxBoardCorners = 100000;  // far beyond any printable board

template <int R, int C>
bool read_matx(const cv::FileNode& node, cv::Matx<double, R, C>& out) {
  cv::Mat m;
  if (!read_small_matrix(node, m) || m.rows * m.cols * m.channels() != R * C) return false;
  m.convertTo(m, CV_64F);
  out = cv::Matx<double, R, C>(m.reshape(1, R));
  return true;
}

// Local copies of plane's names: io links below plane in the static link order, so it uses only
// plane's types, not its functions.
const char* corner_name(plane::OriginCorner c) {
  static const char* names[] = {"tl", "tr", "br", "bl"};
  return names[int(c)];
}

plane::OriginCorner corner_from(const std::string& name) {
  for (int k = 0; k < 4; ++k)
    if (name == corner_name(plane::OriginCorner(k))) return plane::OriginCorner(k);
  return plane::OriginCorner::kTopLeft;
}

namespace fs_path = std::filesystem;

// The background photo's path as stored: relative to the calibration file's folder, so that the
// folder can be moved or shared as a whole; absolute where no relative path exists.
std::string path_relative_to_file(const std::string& target, const std::string& file) {
  std::error_code ec;
  const fs_path::path folder = fs_path::absolute(fs_path::path(file), ec).parent_path();
  const fs_path::path absolute_target = fs_path::absolute(fs_path::path(target), ec);
  if (ec) return target;
  const fs_path::path relative =
      absolute_target.lexically_normal().lexically_relative(folder.lexically_normal());
  return relative.empty() ? absolute_target.lexically_normal().string() : relative.string();
}

std::string path_resolved_from_file(const std::string& stored, const std::string& file) {
  const fs_path::path p(stored);
  if (p.is_absolute()) return p.lexically_normal().string();
  return (fs_path::path(file).parent_path() / p).lexically_normal().string();
}

void write_background(cv::FileStorage& fs, const plane::BackgroundReference& b,
                      const std::string& file) {
  fs << "background_image" << path_relative_to_file(b.path, file);
  fs << "background_width" << b.image_size.width << "background_height" << b.image_size.height;
  fs << "background_hash" << b.content_hash;
}

// nullopt without the keys; a sentence in `error` when they are there but incomplete.
std::optional<plane::BackgroundReference> read_background(const cv::FileStorage& fs,
                                                          const std::string& file,
                                                          std::string& error) {
  if (fs["background_image"].empty()) return std::nullopt;
  std::string stored;
  plane::BackgroundReference b;
  fs["background_image"] >> stored;
  fs["background_width"] >> b.image_size.width;
  fs["background_height"] >> b.image_size.height;
  fs["background_hash"] >> b.content_hash;
  if (stored.empty() || b.content_hash.empty() || b.image_size.width <= 0 ||
      b.image_size.height <= 0 || b.image_size.width > kMaxImageSide ||
      b.image_size.height > kMaxImageSide) {
    error = file + " names a background photo without its size or hash";
    return std::nullopt;
  }
  b.path = path_resolved_from_file(stored, file);
  return b;
}

}  // namespace

std::variant<plane::BackgroundReference, std::string> describe_background_file(
    const std::string& path, cv::Size image_size) {
  const std::optional<std::string> hash = file_content_hash(path);
  if (!hash) return "cannot read the background photo " + path;
  return plane::BackgroundReference{path, image_size, *hash};
}

std::string verify_background_file(const plane::BackgroundReference& b) {
  if (!std::filesystem::exists(b.path))
    return "the background photo " + b.path + " kept with the calibration no longer exists";
  const std::optional<std::string> hash = file_content_hash(b.path);
  if (!hash) return "cannot read the background photo " + b.path;
  if (*hash != b.content_hash)
    return "the background photo " + b.path +
           " has changed since the calibration was made (calibrate again with "
           "--keep-background, or give --background)";
  return "";
}

std::string write_plane_calibration(const std::string& path, const plane::PlaneCalibration& c) {
  try {
    cv::FileStorage fs;
    if (!fs.open(path, cv::FileStorage::WRITE)) return "cannot write " + path;
    fs << "format" << kFormat;
    fs << "image_width" << c.image_size.width << "image_height" << c.image_size.height;
    fs << "board_inner_cols" << c.board.inner_cols << "board_inner_rows" << c.board.inner_rows;
    fs << "square_mm" << c.board.square_mm;
    fs << "origin" << corner_name(c.origin) << "x_clockwise" << int(c.x_clockwise);
    fs << "finder" << c.finder;
    fs << "plane_from_image" << cv::Mat(c.plane_from_image);
    fs << "mm_per_px" << c.mm_per_px;
    fs << "origin_in_image" << c.origin_in_image;
    fs << "board_width_mm" << c.board_size_mm.width << "board_height_mm" << c.board_size_mm.height;
    fs << "corners_along_x" << c.corners_along_x << "corners_along_y" << c.corners_along_y;
    cv::Mat corners(int(c.corners_in_image.size()), 2, CV_64F);
    for (size_t k = 0; k < c.corners_in_image.size(); ++k) {
      corners.at<double>(int(k), 0) = c.corners_in_image[k].x;
      corners.at<double>(int(k), 1) = c.corners_in_image[k].y;
    }
    fs << "corners_in_image" << corners;
    fs << "rms_mm" << c.rms_mm << "up_sign" << c.up_sign;
    if (c.pose) {
      fs << "camera_matrix" << cv::Mat(c.pose->intrinsics.camera_matrix);
      fs << "distortion_coefficients" << cv::Mat(c.pose->intrinsics.distortion, true);
      fs << "rotation_cam_from_plane" << cv::Mat(c.pose->cam_from_plane.rotation);
      fs << "translation_cam_from_plane" << cv::Mat(c.pose->cam_from_plane.translation);
      fs << "pose_from_given_intrinsics" << int(c.pose->from_given_intrinsics);
      fs << "tilt_deg" << c.pose->tilt_deg;
    }
    if (c.background) write_background(fs, *c.background, path);
    fs.release();
  } catch (const cv::Exception& e) {
    return "cannot write " + path + ": " + e.what();
  }
  return "";
}

static std::variant<plane::PlaneCalibration, std::string> read_plane_calibration_or_reason(
    const std::string& path) {
  if (!std::filesystem::exists(path))
    return "the plane calibration file " + path + " does not exist";
  try {
    cv::FileStorage fs;
    if (!open_calibration_file(path, fs)) return path + " is not a readable YAML/XML file";
    std::string format;
    fs["format"] >> format;
    if (format != kFormat)
      return path +
             " is not a camruler plane calibration (make one with `camruler plane calibrate`)";
    plane::PlaneCalibration c;
    fs["image_width"] >> c.image_size.width;
    fs["image_height"] >> c.image_size.height;
    fs["board_inner_cols"] >> c.board.inner_cols;
    fs["board_inner_rows"] >> c.board.inner_rows;
    fs["square_mm"] >> c.board.square_mm;
    std::string origin;
    fs["origin"] >> origin;
    c.origin = corner_from(origin);
    int clockwise = 1;
    fs["x_clockwise"] >> clockwise;
    c.x_clockwise = clockwise != 0;
    fs["finder"] >> c.finder;
    if (!read_matx(fs["plane_from_image"], c.plane_from_image))
      return path + " has no valid plane_from_image homography";
    fs["mm_per_px"] >> c.mm_per_px;
    fs["origin_in_image"] >> c.origin_in_image;
    fs["board_width_mm"] >> c.board_size_mm.width;
    fs["board_height_mm"] >> c.board_size_mm.height;
    fs["corners_along_x"] >> c.corners_along_x;
    fs["corners_along_y"] >> c.corners_along_y;
    cv::Mat corners;
    read_small_matrix(fs["corners_in_image"], corners, 2 * kMaxBoardCorners);
    if (!corners.empty() && corners.cols == 2) {
      corners.convertTo(corners, CV_64F);
      for (int r = 0; r < corners.rows; ++r)
        c.corners_in_image.emplace_back(corners.at<double>(r, 0), corners.at<double>(r, 1));
    }
    fs["rms_mm"] >> c.rms_mm;
    fs["up_sign"] >> c.up_sign;
    if (c.up_sign != 1) c.up_sign = -1;
    // Each side on its own: a corrupt file's sides multiplied can overflow.
    const bool size_ok = c.image_size.width > 0 && c.image_size.height > 0 &&
                         c.image_size.width <= kMaxImageSide &&
                         c.image_size.height <= kMaxImageSide;
    if (!size_ok || !c.board.valid() || c.corners_along_x < 2 || c.corners_along_y < 2)
      return path + " is incomplete (image size, board or corner counts missing)";
    plane::CameraPose pose;
    if (read_matx(fs["camera_matrix"], pose.intrinsics.camera_matrix) &&
        read_matx(fs["rotation_cam_from_plane"], pose.cam_from_plane.rotation)) {
      cv::Matx31d t;
      if (!read_matx(fs["translation_cam_from_plane"], t))
        return path + " has a pose without translation";
      pose.cam_from_plane.translation = {t(0), t(1), t(2)};
      cv::Mat d;
      read_small_matrix(fs["distortion_coefficients"], d);
      if (!d.empty()) {
        d.reshape(1).convertTo(d, CV_64F);
        pose.intrinsics.distortion.assign(d.begin<double>(), d.end<double>());
      }
      int given = 0;
      fs["pose_from_given_intrinsics"] >> given;
      pose.from_given_intrinsics = given != 0;
      fs["tilt_deg"] >> pose.tilt_deg;
      c.pose = pose;
    }
    std::string background_error;
    c.background = read_background(fs, path, background_error);
    if (!background_error.empty()) return background_error;
    return c;
  } catch (const std::exception& e) {  // cv::Exception, or the standard library's
    return path + " could not be parsed: " + e.what();
  }
}

static std::variant<CameraIntrinsics, std::string> read_camera_intrinsics_or_reason(
    const std::string& path) {
  if (!std::filesystem::exists(path)) return "the intrinsics file " + path + " does not exist";
  try {
    cv::FileStorage fs;
    if (!open_calibration_file(path, fs)) return path + " is not a readable YAML/XML file";
    CameraIntrinsics in;
    const char* k_keys[] = {"camera_matrix", "M1", "K"};
    const char* d_keys[] = {"distortion_coefficients", "D1", "D"};
    bool found = false;
    for (int i = 0; i < 3 && !found; ++i) {
      found = read_matx(fs[k_keys[i]], in.camera_matrix);
      if (found) {
        cv::Mat d;
        read_small_matrix(fs[d_keys[i]], d);
        if (!d.empty()) {
          d.reshape(1).convertTo(d, CV_64F);
          in.distortion.assign(d.begin<double>(), d.end<double>());
        }
      }
    }
    if (!found) return path + " has no camera_matrix (make one with `camruler calibrate`)";
    if (in.camera_matrix(0, 0) <= 0 || in.camera_matrix(1, 1) <= 0)
      return path + " has an invalid camera_matrix";
    fs["image_width"] >> in.image_size.width;
    fs["image_height"] >> in.image_size.height;
    return in;
  } catch (const std::exception& e) {  // cv::Exception, or the standard library's
    return path + " could not be parsed: " + e.what();
  }
}

Result<plane::PlaneCalibration> read_plane_calibration(const std::string& path) {
  return calibration_result(read_plane_calibration_or_reason(path), path);
}

Result<CameraIntrinsics> read_camera_intrinsics(const std::string& path) {
  return calibration_result(read_camera_intrinsics_or_reason(path), path);
}

}  // namespace camruler::io
