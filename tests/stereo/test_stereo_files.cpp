#include "camruler/io/stereo_calibration_io.h"
#include "camruler/io/stereo_model_io.h"
#include "camruler/stereo/board_calibration.h"

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <unistd.h>
#include <filesystem>
#include <fstream>

namespace camruler {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("camruler_stereo_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

stereo::StereoCalibration sample_calibration() {
  stereo::StereoCalibration c;
  c.image_size = {640, 480};
  c.left_camera_matrix = (cv::Mat_<double>(3, 3) << 800, 0, 320, 0, 801, 240, 0, 0, 1);
  c.right_camera_matrix = (cv::Mat_<double>(3, 3) << 805, 0, 322, 0, 806, 238, 0, 0, 1);
  c.left_distortion = (cv::Mat_<double>(1, 5) << -0.1, 0.02, 0.001, -0.002, 0.0);
  c.right_distortion = (cv::Mat_<double>(1, 5) << -0.12, 0.03, 0.0, 0.001, 0.0);
  cv::Rodrigues(cv::Vec3d(0.01, -0.02, 0.003), c.rotation_right_from_left);
  c.translation_right_from_left = (cv::Mat_<double>(3, 1) << -75, 0.4, 0.2);
  c.essential = cv::Mat::eye(3, 3, CV_64F);
  c.fundamental = cv::Mat::eye(3, 3, CV_64F);
  stereo::compute_rectification(c);
  c.rms_left_px = 0.21;
  c.rms_right_px = 0.23;
  c.rms_pair_px = 0.3;
  return c;
}

void expect_same(const cv::Mat& a, const cv::Mat& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_LT(cv::norm(a, b, cv::NORM_INF), 1e-12);
}

TEST(StereoCalibrationFile, RoundTrips) {
  const stereo::StereoCalibration c = sample_calibration();
  for (const char* ext : {".yml", ".xml"}) {
    const std::string path = temp_path(std::string("rig") + ext);
    ASSERT_EQ(io::write_stereo_calibration(path, c), "");
    auto read = io::read_stereo_calibration(path);
    ASSERT_TRUE(std::holds_alternative<stereo::StereoCalibration>(read)) << read.error().message;
    const auto& r = std::get<stereo::StereoCalibration>(read);
    EXPECT_EQ(r.image_size, c.image_size);
    expect_same(r.left_camera_matrix, c.left_camera_matrix);
    expect_same(r.right_distortion, c.right_distortion);
    expect_same(r.rotation_right_from_left, c.rotation_right_from_left);
    expect_same(r.translation_right_from_left, c.translation_right_from_left);
    expect_same(r.left_projection, c.left_projection);
    expect_same(r.disparity_to_depth, c.disparity_to_depth);
    EXPECT_DOUBLE_EQ(r.rms_pair_px, 0.3);
    EXPECT_TRUE(r.has_rectification());
    std::filesystem::remove(path);
  }
}

TEST(StereoCalibrationFile, ReadsOpenCvSamplesIntrinsicsAndExtrinsicsFiles) {
  // What samples/cpp/stereo_calib.cpp writes: intrinsics.yml (M1 D1 M2 D2) and extrinsics.yml.
  const stereo::StereoCalibration c = sample_calibration();
  const std::string intr = temp_path("intrinsics.yml"), extr = temp_path("extrinsics.yml");
  {
    cv::FileStorage fs(intr, cv::FileStorage::WRITE);
    fs << "M1" << c.left_camera_matrix << "D1" << c.left_distortion << "M2" << c.right_camera_matrix
       << "D2" << c.right_distortion;
  }
  {
    cv::FileStorage fs(extr, cv::FileStorage::WRITE);
    fs << "R" << c.rotation_right_from_left << "T" << c.translation_right_from_left << "R1"
       << c.left_rectification << "R2" << c.right_rectification << "P1" << c.left_projection << "P2"
       << c.right_projection << "Q" << c.disparity_to_depth;
  }
  auto a = io::read_stereo_calibration(intr);
  ASSERT_TRUE(std::holds_alternative<stereo::StereoCalibration>(a));
  EXPECT_EQ(std::get<stereo::StereoCalibration>(a).image_size, cv::Size(0, 0));
  EXPECT_FALSE(std::get<stereo::StereoCalibration>(a).has_rectification());
  auto b = io::read_stereo_calibration(extr, &std::get<stereo::StereoCalibration>(a));
  ASSERT_TRUE(std::holds_alternative<stereo::StereoCalibration>(b));
  EXPECT_TRUE(std::get<stereo::StereoCalibration>(b).has_rectification());
  EXPECT_NEAR(std::get<stereo::StereoCalibration>(b).baseline(), c.baseline(), 1e-9);
  // The extrinsics alone lack the intrinsics.
  auto e = io::read_stereo_calibration(extr);
  ASSERT_TRUE(!e.has_value());
  EXPECT_NE(e.error().message.find("M1"), std::string::npos);
  std::filesystem::remove(intr);
  std::filesystem::remove(extr);
}

TEST(StereoCalibrationFile, BadFilesGetASentence) {
  auto missing = io::read_stereo_calibration("/nonexistent/rig.yml");
  ASSERT_TRUE(!missing.has_value());
  EXPECT_NE(missing.error().message.find("does not exist"), std::string::npos);
  const std::string junk = temp_path("junk.yml");
  std::ofstream(junk) << "this is not yaml: [";
  EXPECT_TRUE(!io::read_stereo_calibration(junk).has_value());
  {
    cv::FileStorage fs(junk, cv::FileStorage::WRITE);
    fs << "M1" << cv::Mat::eye(2, 2, CV_64F) << "D1" << cv::Mat::zeros(1, 5, CV_64F) << "M2"
       << cv::Mat::eye(3, 3, CV_64F) << "D2" << cv::Mat::zeros(1, 5, CV_64F);
  }
  auto shape = io::read_stereo_calibration(junk);
  ASSERT_TRUE(!shape.has_value());
  EXPECT_NE(shape.error().message.find("shape"), std::string::npos);
  std::filesystem::remove(junk);
}

TEST(CameraCalibrationFile, RoundTrips) {
  stereo::CameraCalibration c{
      {{900, 0, 640, 0, 900, 360, 0, 0, 1}, {-0.2, 0.05, 0, 0, 0.01}, {1280, 720}}, 0.25};
  const std::string path = temp_path("cam.yml");
  ASSERT_EQ(io::write_camera_calibration(path, c), "");
  auto r = io::read_camera_calibration(path);
  ASSERT_TRUE(std::holds_alternative<stereo::CameraCalibration>(r));
  const auto& rc = std::get<stereo::CameraCalibration>(r);
  EXPECT_EQ(rc.intrinsics.image_size, c.intrinsics.image_size);
  EXPECT_EQ(rc.intrinsics.camera_matrix, c.intrinsics.camera_matrix);
  EXPECT_EQ(rc.intrinsics.distortion, c.intrinsics.distortion);
  EXPECT_DOUBLE_EQ(rc.rms_px, 0.25);
  std::filesystem::remove(path);
}

TEST(DistanceModelFile, RoundTripsEveryKind) {
  std::vector<stereo::ReferenceSample> samples;
  for (int z = 500; z <= 2000; z += 150)
    samples.push_back({double(z), 60000.0 / z, 160000.0 / z, 120000.0 / z, 200, 150});
  stereo::FitOptions options;
  options.mlp.epochs = 50;
  const stereo::DistanceModel models[] = {
      stereo::DistanceModel::pinhole(800, 75, 1.5),
      stereo::fit_model(stereo::ModelKind::kLinear, samples).model,
      stereo::fit_model(stereo::ModelKind::kMlp, samples, options).model};
  for (const auto& m : models) {
    const std::string path = temp_path("model.yml");
    ASSERT_EQ(io::write_distance_model(path, m), "");
    auto r = io::read_distance_model(path);
    ASSERT_TRUE(std::holds_alternative<stereo::DistanceModel>(r)) << std::get<std::string>(r);
    const auto& rm = std::get<stereo::DistanceModel>(r);
    EXPECT_EQ(rm.kind, m.kind);
    for (double d : {20.0, 50.0, 90.0}) {
      const auto a = m.estimate(d, 100, 80), b = rm.estimate(d, 100, 80);
      ASSERT_TRUE(a && b);
      EXPECT_NEAR(a->distance_mm, b->distance_mm, 1e-9 * a->distance_mm);
      EXPECT_NEAR(a->width_mm, b->width_mm, 1e-9 * a->width_mm);
      EXPECT_NEAR(a->height_mm, b->height_mm, 1e-9 * a->height_mm);
    }
    std::filesystem::remove(path);
  }
  EXPECT_TRUE(std::holds_alternative<std::string>(io::read_distance_model("/nonexistent.yml")));
}

}  // namespace
}  // namespace camruler
