// Several photos measured in parallel come back in their input order, each with its own outcome.
#include "camruler/io/measure_batch.h"

#include "camruler/synth/scene.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace camruler::io {
namespace {

namespace fs = std::filesystem;

// A generated top-down A4 scene written as a JPEG.
std::string write_scene(const fs::path& dir, uint64_t seed) {
  synth::RandomSceneOptions options;
  options.width = 1000;
  options.height = 750;
  options.max_tilt_deg = 5;
  auto spec = synth::random_scene(options, seed);
  spec.jpeg_quality = 95;
  const auto scene = synth::render_scene(spec);
  const fs::path path = dir / ("scene_" + std::to_string(seed) + ".jpg");
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(scene.jpeg.data()), std::streamsize(scene.jpeg.size()));
  return path.string();
}

// `report` is what measuring `path` alone gives.
void expect_same_objects(const measure::MeasureReport& report, const std::string& path) {
  const MeasurePhotoOptions defaults;
  auto alone = measure_photo_file(path, defaults);
  ASSERT_TRUE(std::holds_alternative<PhotoMeasurement>(alone));
  const auto& objects = std::get<PhotoMeasurement>(alone).report.objects;
  ASSERT_EQ(report.objects.size(), objects.size()) << path;
  ASSERT_FALSE(objects.empty()) << path;
  for (size_t i = 0; i < objects.size(); ++i)
    EXPECT_DOUBLE_EQ(report.objects[i].metrics.length_mm, objects[i].metrics.length_mm) << path;
}

TEST(MeasurePhotos, KeepsTheInputOrderWithSeveralWorkers) {
  const fs::path dir = fs::temp_directory_path() / "camruler_measure_batch_test";
  fs::create_directories(dir);
  const std::string a = write_scene(dir, 21), b = write_scene(dir, 22);
  const std::vector<std::string> paths = {a, (dir / "missing.jpg").string(), b};
  MeasureBatchOptions options;
  options.jobs = 3;
  options.photo.keep_image = true;
  std::vector<size_t> progress;
  options.progress = [&](size_t done, size_t n) {
    EXPECT_EQ(n, 3u);
    progress.push_back(done);
  };
  const auto outcomes = measure_photos(paths, options);
  ASSERT_EQ(outcomes.size(), 3u);
  EXPECT_EQ(progress, (std::vector<size_t>{1, 2, 3}));
  ASSERT_TRUE(outcomes[0].ok()) << outcomes[0].error(a);
  expect_same_objects(outcomes[0].report, a);
  EXPECT_EQ(outcomes[0].image.size(), cv::Size(1000, 750));
  EXPECT_FALSE(outcomes[1].ok());
  ASSERT_TRUE(outcomes[1].load_error);
  EXPECT_EQ(outcomes[1].load_error->status, LoadErrorKind::kNotFound);
  EXPECT_NE(outcomes[1].error("missing.jpg").find("cannot open the file"), std::string::npos);
  ASSERT_TRUE(outcomes[2].ok()) << outcomes[2].error(b);
  expect_same_objects(outcomes[2].report, b);
  fs::remove_all(dir);
}

TEST(BatchWorkers, NeverMoreThanThePhotosOrTheDetectors) {
  EXPECT_EQ(batch_workers(8, 3, 0), 3);
  EXPECT_EQ(batch_workers(8, 30, 2), 2);
  EXPECT_EQ(batch_workers(0, 5, 0), 1);
  EXPECT_EQ(batch_workers(4, 0, 0), 1);
}

}  // namespace
}  // namespace camruler::io
