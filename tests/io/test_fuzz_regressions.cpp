// Inputs found by the fuzz harnesses (fuzz/, scripts/fuzz.sh), kept as regression tests: each
// crashed or ran out of memory before its fix.
#include "camruler/io/file_storage_matrix.h"
#include "camruler/io/image_loader.h"
#include "camruler/io/mot_io.h"
#include "camruler/io/plane_calibration_io.h"
#include "camruler/io/stereo_calibration_io.h"

#include "../fuzz/fuzz_inputs.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

namespace camruler::io {
namespace {

std::string written(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("camruler-fuzz-regression-" + name);
  std::ofstream(path) << text;
  return path.string();
}

// A matrix header promising far more values than the file holds: OpenCV would allocate
// rows x cols first (48 GB for the fuzzer's "rows: s", which OpenCV reads as a huge number).
const char* kLyingMatrix =
    "!!opencv-matrix\n   rows: 100000\n   cols: 100000\n   dt: d\n   data: [ 1., 2., 3. ]\n";
const char* kCameraMatrix =
    "!!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 800., 0., 320., 0., 800., "
    "240., 0., 0., 1. ]\n";

TEST(FuzzRegressions, MatrixHeadersAreCheckedAgainstTheirData) {
  const std::string path = written(
      "lying.yml", std::string("%YAML:1.0\n---\nM1: ") + kLyingMatrix + "good: " + kCameraMatrix);
  cv::FileStorage fs(path, cv::FileStorage::READ);
  cv::Mat m;
  EXPECT_FALSE(read_small_matrix(fs["M1"], m));
  EXPECT_TRUE(m.empty());
  ASSERT_TRUE(read_small_matrix(fs["good"], m));
  EXPECT_EQ(m.size(), cv::Size(3, 3));
  EXPECT_FALSE(read_small_matrix(fs["absent"], m));
}

TEST(FuzzRegressions, StereoCalibrationWithALyingMatrixIsAnError) {
  const std::string path = written(
      "stereo.yml", std::string("%YAML:1.0\n---\nM1: ") + kCameraMatrix + "D1: " + kLyingMatrix +
                        "M2: " + kCameraMatrix + "D2: " + kLyingMatrix);
  EXPECT_TRUE(!read_stereo_calibration(path).has_value());
}

TEST(FuzzRegressions, PlaneCalibrationWithALyingMatrixIsAnError) {
  const std::string path =
      written("plane.yml", std::string("%YAML:1.0\n---\nformat: camruler-plane-1\n"
                                       "plane_from_image: ") +
                               kLyingMatrix);
  EXPECT_TRUE(!read_plane_calibration(path).has_value());
  const std::string intrinsics =
      written("intrinsics.yml", std::string("%YAML:1.0\n---\ncamera_matrix: ") + kCameraMatrix +
                                    "distortion_coefficients: " + kLyingMatrix);
  auto read = read_camera_intrinsics(intrinsics);
  ASSERT_TRUE(std::holds_alternative<CameraIntrinsics>(read));
  EXPECT_TRUE(std::get<CameraIntrinsics>(read).distortion.empty());
}

TEST(FuzzRegressions, StrayYamlDirectivesAndMarkersAreAnErrorNotAHang) {
  // OpenCV's YAML parser never returned on this (found as a fuzzer timeout).
  const std::string path = written("directive.yml", "%YAML:1.0\n---%YAML:1.0\n----\n");
  const std::string marker =
      written("marker.yml", "%YAML:1.0matrix: !!opencv-matrix\n   rows: 3\n----[[[[\nf");
  EXPECT_TRUE(!read_plane_calibration(path).has_value());
  EXPECT_TRUE(!read_stereo_calibration(path).has_value());
  EXPECT_TRUE(!read_camera_intrinsics(path).has_value());
  EXPECT_TRUE(!read_plane_calibration(marker).has_value());
}

TEST(FuzzRegressions, ControlBytesInACalibrationFileAreAnErrorNotACrash) {
  // OpenCV's XML parser dereferenced null on a NUL inside an attribute value.
  const std::string path =
      written("nul.xml", std::string("<?xml version=\"1.0\"?>\n<opencv_storage>\n<M1 type_id=") +
                             std::string(2, '\0') + "\"opencv-matrix\"></M1>\n</opencv_storage>\n");
  EXPECT_TRUE(!read_stereo_calibration(path).has_value());
}

TEST(FuzzRegressions, HugeMotCoordinatesSurviveARoundTrip) {
  // format_mot cut this line at 256 characters, so the file it wrote could not be read back.
  const std::string text = "1,-1,1" + std::string(300, '2') + ",120,35,80,0.4,-1,-1,-1\n";
  auto parsed = parse_mot_text(text, "det.txt");
  ASSERT_TRUE(std::holds_alternative<std::vector<MotRecord>>(parsed));
  auto again = parse_mot_text(format_mot(std::get<std::vector<MotRecord>>(parsed)), "again.txt");
  ASSERT_TRUE(std::holds_alternative<std::vector<MotRecord>>(again))
      << std::get<MotReadError>(again).message;
  EXPECT_EQ(std::get<std::vector<MotRecord>>(again).size(), 1u);
}

// Every input the fuzzers kept (tests/fuzz/<harness>/) and every one that crashed before a fix
// (tests/fuzz/regressions/<harness>/) goes through its reader again: no crash, no exception.
using camruler::fuzz_replay::file_contents;
using camruler::fuzz_replay::fuzz_inputs;

TEST(FuzzRegressions, CalibrationInputsReadWithoutCrashing) {
  auto inputs = fuzz_inputs("stereo_calibration");
  const auto plane_inputs = fuzz_inputs("plane_calibration");
  inputs.insert(inputs.end(), plane_inputs.begin(), plane_inputs.end());
  ASSERT_FALSE(inputs.empty());
  for (const auto& input : inputs) {
    SCOPED_TRACE(input.string());
    const std::string text = file_contents(input);
    const std::string path = written(text.starts_with("<") ? "input.xml" : "input.yml", text);
    (void)read_stereo_calibration(path);
    (void)read_camera_calibration(path);
    (void)read_plane_calibration(path);
    (void)read_camera_intrinsics(path);
  }
}

TEST(FuzzRegressions, MotAndImageInputsReadWithoutCrashing) {
  for (const auto& input : fuzz_inputs("mot_reader"))
    (void)parse_mot_text(file_contents(input), "x");
  LoadOptions small;
  small.max_megapixels = 4;
  small.max_megapixels_other_formats = 2;
  for (const auto& input : fuzz_inputs("image_loader")) {
    const std::string bytes = file_contents(input);
    (void)decode_image(std::vector<uint8_t>(bytes.begin(), bytes.end()), "x", small);
  }
}

}  // namespace
}  // namespace camruler::io
