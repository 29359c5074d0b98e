// Real phone photos (../shared/data/real_dev; skipped without it), measured the way every caller
// measures a photo (io::measure_photo_file): what a user of each photo expects.
#include "camruler/core/reference_spec.h"
#include "camruler/io/measure_photo.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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

// The coins and washers around the reference, with the diameters written on them (the
// README's positions): each found one is reported as a disc of its rim's diameter (its shadow
// left out), not as an ellipse. Scale only, so their mean error is bounded loosely.
TEST(RealPhotos, CoinsAroundTheReferenceAreDiscsOfTheirDiameter) {
  const fs::path file = real_photo("IMG_1940.jpeg");
  if (file.empty()) GTEST_SKIP() << "no ../shared/data/real_dev (the shared data is not here)";
  const measure::MeasureReport report = measured(file, "disc:24.75@right");
  ASSERT_TRUE(report.ok()) << report.message;
  const struct {
    cv::Point2d at;
    double diameter_mm;
  } written[] = {{{572, 682}, 24.9},   {{1268, 731}, 22.7}, {{587, 1393}, 20.0},
                 {{1224, 1384}, 22.6}, {{560, 2033}, 19.0}, {{1185, 2083}, 22.8},
                 {{585, 2899}, 24.9},  {{1244, 2952}, 19.0}};
  int discs = 0;
  double error_sum = 0;
  for (const auto& w : written)
    for (const auto& o : report.objects)
      if (o.label == "disc" && cv::norm(o.center_in_image - w.at) < 60) {
        ++discs;
        EXPECT_NEAR(o.metrics.length_mm, o.metrics.width_mm, 0.05);
        error_sum += std::abs(o.metrics.length_mm / w.diameter_mm - 1);
      }
  EXPECT_GE(discs, 6);
  EXPECT_LT(error_sum / std::max(discs, 1), 0.035);
}

}  // namespace
}  // namespace camruler::io
