#include "camruler/io/stereo_calibration_io.h"

#include "camruler/io/calibration_result.h"

#include "camruler/io/calibration_file.h"
#include "camruler/io/file_storage_matrix.h"

#include <opencv2/core.hpp>

#include <cmath>
#include <filesystem>

namespace camruler::io {

namespace {

void write_if(cv::FileStorage& fs, const char* key, const cv::Mat& m) {
  if (!m.empty()) fs << key << m;
}

void write_if(cv::FileStorage& fs, const char* key, double v) {
  if (std::isfinite(v)) fs << key << v;
}

// Reads a matrix as CV_64F; keeps `out` when the key is absent. Returns false on a malformed one.
bool read_mat(const cv::FileStorage& fs, const char* key, cv::Mat& out) {
  // OpenCV's parser throws on some malformed files only when a node is looked up.
  try {
    const cv::FileNode node = fs[key];
    if (node.empty()) return true;
    cv::Mat m;
    if (!read_small_matrix(node, m)) return false;
    m.convertTo(out, CV_64F);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

double read_double(const cv::FileStorage& fs, const char* key, double fallback) {
  try {
    const cv::FileNode node = fs[key];
    if (node.empty() || !node.isReal()) return node.isInt() ? double(int(node)) : fallback;
    return double(node);
  } catch (const std::exception&) {
    return fallback;
  }
}

std::string open_error(const std::string& path) {
  if (!std::filesystem::exists(path)) return "calibration file " + path + " does not exist";
  return "calibration file " + path + " is not an OpenCV YAML/XML FileStorage file";
}

bool shape_is(const cv::Mat& m, int rows, int cols) {
  return m.empty() || (m.rows == rows && m.cols == cols);
}

bool is_distortion(const cv::Mat& m) {
  return m.empty() || ((m.rows == 1 || m.cols == 1) && m.total() >= 4 && m.total() <= 14);
}

}  // namespace

std::string write_stereo_calibration(const std::string& path, const stereo::StereoCalibration& c) {
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::WRITE)) return "cannot write " + path;
    fs << "image_width" << c.image_size.width << "image_height" << c.image_size.height;
    write_if(fs, "M1", c.left_camera_matrix);
    write_if(fs, "D1", c.left_distortion);
    write_if(fs, "M2", c.right_camera_matrix);
    write_if(fs, "D2", c.right_distortion);
    write_if(fs, "R", c.rotation_right_from_left);
    write_if(fs, "T", c.translation_right_from_left);
    write_if(fs, "E", c.essential);
    write_if(fs, "F", c.fundamental);
    write_if(fs, "R1", c.left_rectification);
    write_if(fs, "R2", c.right_rectification);
    write_if(fs, "P1", c.left_projection);
    write_if(fs, "P2", c.right_projection);
    write_if(fs, "Q", c.disparity_to_depth);
    write_if(fs, "rms_left", c.rms_left_px);
    write_if(fs, "rms_right", c.rms_right_px);
    write_if(fs, "rms_pair", c.rms_pair_px);
    fs.release();
  } catch (const cv::Exception& e) {
    return "cannot write " + path + ": " + e.err;
  }
  return {};
}

static std::variant<stereo::StereoCalibration, std::string> read_stereo_calibration_or_reason(
    const std::string& path, const stereo::StereoCalibration* merge_into) {
  stereo::StereoCalibration c;
  if (merge_into) c = *merge_into;
  cv::FileStorage fs;
  try {
    if (!open_calibration_file(path, fs)) return open_error(path);
  } catch (const std::exception&) {
    return open_error(path);
  }
  struct Key {
    const char* name;
    cv::Mat* mat;
  };
  const Key keys[] = {{"M1", &c.left_camera_matrix},
                      {"D1", &c.left_distortion},
                      {"M2", &c.right_camera_matrix},
                      {"D2", &c.right_distortion},
                      {"R", &c.rotation_right_from_left},
                      {"T", &c.translation_right_from_left},
                      {"E", &c.essential},
                      {"F", &c.fundamental},
                      {"R1", &c.left_rectification},
                      {"R2", &c.right_rectification},
                      {"P1", &c.left_projection},
                      {"P2", &c.right_projection},
                      {"Q", &c.disparity_to_depth}};
  for (const Key& key : keys)
    if (!read_mat(fs, key.name, *key.mat))
      return "calibration file " + path + ": " + key.name + " is not a matrix";
  const int width = int(read_double(fs, "image_width", c.image_size.width));
  const int height = int(read_double(fs, "image_height", c.image_size.height));
  c.image_size = cv::Size(width, height);
  c.rms_left_px = read_double(fs, "rms_left", c.rms_left_px);
  c.rms_right_px = read_double(fs, "rms_right", c.rms_right_px);
  c.rms_pair_px = read_double(fs, "rms_pair", c.rms_pair_px);
  if (c.left_camera_matrix.empty() || c.right_camera_matrix.empty() || c.left_distortion.empty() ||
      c.right_distortion.empty())
    return "calibration file " + path + " lacks the intrinsics M1 D1 M2 D2";
  if (!shape_is(c.left_camera_matrix, 3, 3) || !shape_is(c.right_camera_matrix, 3, 3) ||
      !is_distortion(c.left_distortion) || !is_distortion(c.right_distortion) ||
      !shape_is(c.rotation_right_from_left, 3, 3) || !shape_is(c.left_rectification, 3, 3) ||
      !shape_is(c.right_rectification, 3, 3) || !shape_is(c.left_projection, 3, 4) ||
      !shape_is(c.right_projection, 3, 4) || !shape_is(c.disparity_to_depth, 4, 4) ||
      !(c.translation_right_from_left.empty() || c.translation_right_from_left.total() == 3))
    return "calibration file " + path + " has a matrix of the wrong shape";
  if (!c.translation_right_from_left.empty())
    c.translation_right_from_left = c.translation_right_from_left.reshape(1, 3);
  return c;
}

std::string write_camera_calibration(const std::string& path, const stereo::CameraCalibration& c) {
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::WRITE)) return "cannot write " + path;
    const auto& k = c.intrinsics;
    fs << "image_width" << k.image_size.width << "image_height" << k.image_size.height;
    write_if(fs, "camera_matrix", cv::Mat(k.camera_matrix));
    if (!k.distortion.empty())
      write_if(fs, "distortion_coefficients", cv::Mat(k.distortion).reshape(1, 1));
    write_if(fs, "avg_reprojection_error", c.rms_px);
    fs.release();
  } catch (const cv::Exception& e) {
    return "cannot write " + path + ": " + e.err;
  }
  return {};
}

static std::variant<stereo::CameraCalibration, std::string> read_camera_calibration_or_reason(
    const std::string& path) {
  cv::FileStorage fs;
  try {
    if (!open_calibration_file(path, fs)) return open_error(path);
  } catch (const std::exception&) {
    return open_error(path);
  }
  cv::Mat camera_matrix, distortion;
  if (!read_mat(fs, "camera_matrix", camera_matrix) ||
      !read_mat(fs, "distortion_coefficients", distortion) || camera_matrix.empty() ||
      !shape_is(camera_matrix, 3, 3) || !is_distortion(distortion))
    return "calibration file " + path + " lacks a 3x3 camera_matrix and distortion_coefficients";
  stereo::CameraCalibration c;
  c.intrinsics.camera_matrix = cv::Matx33d(camera_matrix);
  if (!distortion.empty()) c.intrinsics.distortion = distortion.reshape(1, 1);
  c.intrinsics.image_size =
      cv::Size(int(read_double(fs, "image_width", 0)), int(read_double(fs, "image_height", 0)));
  c.rms_px = read_double(fs, "avg_reprojection_error", c.rms_px);
  return c;
}

Result<stereo::StereoCalibration> read_stereo_calibration(
    const std::string& path, const stereo::StereoCalibration* merge_into) {
  return calibration_result(read_stereo_calibration_or_reason(path, merge_into), path);
}

Result<stereo::CameraCalibration> read_camera_calibration(const std::string& path) {
  return calibration_result(read_camera_calibration_or_reason(path), path);
}

}  // namespace camruler::io
