// The empty cell's photo kept beside a plane calibration: stored relative to the calibration
// file's folder, read back resolved, and a replaced or removed photo detected by its hash.
#include "../../apps/camruler/exit_codes.h"
#include "../detect/cli_run.h"
#include "camruler/io/file_hash.h"
#include "camruler/io/plane_calibration_io.h"
#include "camruler/synth/workplane_scene.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace camruler::io {
namespace {

namespace fs = std::filesystem;

fs::path test_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::temp_directory_path() / "camruler_background_test" / info->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string text_of(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A complete calibration as the reader requires it (values need not be a real camera's).
plane::PlaneCalibration minimal_calibration() {
  plane::PlaneCalibration c;
  c.image_size = {64, 48};
  c.board = {3, 2, 10.0};
  c.finder = "sb";
  c.plane_from_image = cv::Matx33d(0.5, 0, -3, 0, 0.5, -2, 0, 0, 1);
  c.corners_along_x = 3;
  c.corners_along_y = 2;
  c.corners_in_image = {{26, 24}, {46, 24}, {66, 24}, {26, 44}, {46, 44}, {66, 44}};
  return c;
}

fs::path write_photo(const fs::path& path, int value) {
  fs::create_directories(path.parent_path());
  EXPECT_TRUE(cv::imwrite(path.string(), cv::Mat(48, 64, CV_8UC3, cv::Scalar::all(value))));
  return path;
}

TEST(FileContentHash, SameBytesSameHashOtherBytesOtherHash) {
  const fs::path dir = test_dir();
  const fs::path a = write_photo(dir / "a.png", 100), b = write_photo(dir / "b.png", 100),
                 c = write_photo(dir / "c.png", 101);
  const auto ha = file_content_hash(a.string()), hb = file_content_hash(b.string()),
             hc = file_content_hash(c.string());
  ASSERT_TRUE(ha && hb && hc);
  EXPECT_EQ(*ha, *hb);
  EXPECT_NE(*ha, *hc);
  EXPECT_EQ(ha->rfind("fnv1a64:", 0), 0u);
  EXPECT_EQ(ha->size(), 8u + 16u);
  EXPECT_FALSE(file_content_hash((dir / "missing.png").string()));
  // A device named as the photo is refused, not read for ever.
  EXPECT_FALSE(file_content_hash("/dev/zero"));
  EXPECT_FALSE(file_content_hash(dir.string()));
}

TEST(PlaneCalibrationBackground, StoredRelativeToTheFileAndResolvedOnReading) {
  const fs::path dir = test_dir();
  const fs::path photo = write_photo(dir / "photos" / "empty.png", 90);
  const fs::path yaml = dir / "calib" / "plane.yaml";
  fs::create_directories(yaml.parent_path());
  plane::PlaneCalibration c = minimal_calibration();
  auto described = describe_background_file(photo.string(), {64, 48});
  ASSERT_TRUE(std::holds_alternative<plane::BackgroundReference>(described))
      << std::get<std::string>(described);
  c.background = std::get<plane::BackgroundReference>(described);
  ASSERT_EQ(write_plane_calibration(yaml.string(), c), "");
  EXPECT_NE(text_of(yaml).find("background_image: \"../photos/empty.png\""), std::string::npos)
      << text_of(yaml);

  // Moving the folder as a whole keeps the reference valid.
  const fs::path moved = dir.parent_path() / (dir.filename().string() + "_moved");
  fs::remove_all(moved);
  fs::rename(dir, moved);
  auto read = read_plane_calibration((moved / "calib" / "plane.yaml").string());
  ASSERT_TRUE(std::holds_alternative<plane::PlaneCalibration>(read)) << read.error().message;
  const plane::PlaneCalibration& back = std::get<plane::PlaneCalibration>(read);
  ASSERT_TRUE(back.background);
  EXPECT_TRUE(fs::equivalent(back.background->path, moved / "photos" / "empty.png"));
  EXPECT_EQ(back.background->image_size, cv::Size(64, 48));
  EXPECT_EQ(back.background->content_hash, c.background->content_hash);
  EXPECT_EQ(verify_background_file(*back.background), "");
  fs::remove_all(moved);
}

TEST(PlaneCalibrationBackground, WithoutTheKeysThereIsNoBackground) {
  const fs::path dir = test_dir();
  ASSERT_EQ(write_plane_calibration((dir / "plane.yaml").string(), minimal_calibration()), "");
  EXPECT_EQ(text_of(dir / "plane.yaml").find("background"), std::string::npos);
  auto read = read_plane_calibration((dir / "plane.yaml").string());
  ASSERT_TRUE(std::holds_alternative<plane::PlaneCalibration>(read));
  EXPECT_FALSE(std::get<plane::PlaneCalibration>(read).background);
}

TEST(PlaneCalibrationBackground, AReplacedOrRemovedPhotoIsDetected) {
  const fs::path dir = test_dir();
  const fs::path photo = write_photo(dir / "empty.png", 90);
  auto described = describe_background_file(photo.string(), {64, 48});
  ASSERT_TRUE(std::holds_alternative<plane::BackgroundReference>(described));
  const auto reference = std::get<plane::BackgroundReference>(described);
  EXPECT_EQ(verify_background_file(reference), "");
  write_photo(photo, 91);
  EXPECT_NE(verify_background_file(reference).find("has changed since the calibration"),
            std::string::npos);
  fs::remove(photo);
  EXPECT_NE(verify_background_file(reference).find("no longer exists"), std::string::npos);
  EXPECT_TRUE(std::holds_alternative<std::string>(describe_background_file(photo.string(), {})));
}

TEST(PlaneCalibrationBackground, ABackgroundWithoutItsHashIsRefused) {
  const fs::path dir = test_dir();
  const fs::path yaml = dir / "plane.yaml";
  plane::PlaneCalibration c = minimal_calibration();
  c.background = plane::BackgroundReference{(dir / "empty.png").string(), {64, 48}, ""};
  ASSERT_EQ(write_plane_calibration(yaml.string(), c), "");
  auto read = read_plane_calibration(yaml.string());
  ASSERT_TRUE(!read.has_value());
  EXPECT_NE(read.error().message.find("without its size or hash"), std::string::npos);
}

TEST(PlaneCalibrateCli, KeepBackgroundNamesThePhotoInTheCalibration) {
  const fs::path dir = test_dir();
  synth::RandomWorkplaneOptions options;
  options.width = 800;
  options.height = 600;
  options.f_px = 800;
  const synth::WorkplaneSceneSpec spec = synth::random_workplane_scene(options, 3);
  const fs::path photo = dir / "empty.png";
  ASSERT_TRUE(cv::imwrite(photo.string(), synth::render_workplane(spec, false).bgr));
  const std::string board = std::to_string(spec.board_squares_x - 1) + "x" +
                            std::to_string(spec.board_squares_y - 1) + " --square " +
                            std::to_string(spec.square_mm);
  const fs::path yaml = dir / "out" / "plane.yaml";
  fs::create_directories(yaml.parent_path());

  const detect::CliRun no_out = detect::run_camruler("plane calibrate '" + photo.string() +
                                                     "' --board " + board + " --keep-background");
  EXPECT_EQ(no_out.code, app::kExitUsage) << no_out.output;
  EXPECT_NE(no_out.output.find("give -o"), std::string::npos) << no_out.output;

  const detect::CliRun r =
      detect::run_camruler("plane calibrate '" + photo.string() + "' --board " + board + " -o '" +
                           yaml.string() + "' --keep-background");
  ASSERT_EQ(r.code, app::kExitOk) << r.output;
  auto read = read_plane_calibration(yaml.string());
  ASSERT_TRUE(std::holds_alternative<plane::PlaneCalibration>(read)) << read.error().message;
  const plane::PlaneCalibration& c = std::get<plane::PlaneCalibration>(read);
  ASSERT_TRUE(c.background);
  EXPECT_TRUE(fs::equivalent(c.background->path, photo));
  EXPECT_EQ(c.background->image_size, cv::Size(800, 600));
  EXPECT_EQ(verify_background_file(*c.background), "");
}

}  // namespace
}  // namespace camruler::io
