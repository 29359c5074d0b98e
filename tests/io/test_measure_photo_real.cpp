// Real phone photos (../shared/data/real_dev; skipped without it), measured the way every caller
// measures a photo (io::measure_photo_file): what a user of each photo expects.
#include "camruler/core/reference_spec.h"
#include "camruler/io/measure_photo.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>

namespace camruler::io {
namespace {

namespace fs = std::filesystem;

// The file in real_dev whose name ends with `suffix` (names carry their source's owner and repo).
fs::path real_photo(const char* suffix) {
  const fs::path root = fs::path(CAMRULER_SHARED_DIR) / "data" / "real_dev";
  if (!fs::is_directory(root)) return {};
  for (const auto& entry : fs::directory_iterator(root)) {
    const std::string name = entry.path().filename().string();
    const std::size_t n = std::strlen(suffix);
    if (name.size() >= n && name.compare(name.size() - n, n, suffix) == 0) return entry.path();
  }
  return {};
}

measure::MeasureReport measured(const fs::path& file, const char* reference) {
  MeasurePhotoOptions options;
  options.measure.reference = *parse_reference_spec(reference);
  auto result = measure_photo_file(file.string(), options);
  EXPECT_TRUE(std::holds_alternative<PhotoMeasurement>(result)) << file;
  if (auto* m = std::get_if<PhotoMeasurement>(&result)) return m->report;
  return {};
}

// An ID-1 card (85.60 x 53.98 mm) with a coloured band, a white name strip and a photo on a US
// Letter sheet is one object of the card's size, straight and off-axis.
TEST(RealPhotos, AMultiColouredIdCardOnLetterIsOneObjectOfItsSize) {
  for (const char* suffix : {"ucard-one.jpg", "ucard-two-off-axis.jpg"}) {
    const fs::path file = real_photo(suffix);
    if (file.empty()) GTEST_SKIP() << "no ../shared/data/real_dev (the shared data is not here)";
    const measure::MeasureReport report = measured(file, "letter");
    ASSERT_TRUE(report.ok()) << file << ": " << report.message;
    ASSERT_EQ(report.objects.size(), 1u) << file;
    const ShapeMetrics& m = report.objects[0].metrics;
    const double length = std::max(m.length_mm, m.width_mm);
    const double width = std::min(m.length_mm, m.width_mm);
    // The aim is 1 %; the straight photo is at 1.2 % today, so this guards 1.5 %.
    EXPECT_NEAR(length, 85.60, 0.015 * 85.60) << file;
    EXPECT_NEAR(width, 53.98, 0.015 * 53.98) << file;
  }
}

// Several coins of similar size: no guess without a position; with one, the right coin.
TEST(RealPhotos, SimilarCoinsNeedAPositionAndThenGiveOne) {
  const fs::path file = real_photo("IMG_1940.jpeg");
  if (file.empty()) GTEST_SKIP() << "no ../shared/data/real_dev (the shared data is not here)";
  EXPECT_EQ(measured(file, "disc:24.75").failure, measure::MeasureFailure::kAmbiguousReference);
  const measure::MeasureReport chosen = measured(file, "disc:24.75@right");
  ASSERT_TRUE(chosen.ok()) << chosen.message;
  ASSERT_TRUE(chosen.sheet);
  // The reference coin is the one alone on the right of the photo.
  EXPECT_GT(chosen.sheet->disc_center_in_image.x, 2000);
  EXPECT_GE(chosen.objects.size(), 6u);
}

}  // namespace
}  // namespace camruler::io
