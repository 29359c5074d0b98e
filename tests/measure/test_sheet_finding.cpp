// Sheet finding on rendered photos of the hard cases: paper on a near-white textured table, a
// corner covered, a coloured card lying across a side, and the same photo at two resolutions.
#include "camruler/measure/sheet_confidence.h"
#include "camruler/measure/sheet_detector.h"
#include "camruler/measure/sheet_orientation.h"
#include "camruler/measure/sheet_side_fit.h"
#include "sheet_test_geometry.h"

#include <opencv2/imgproc.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace camruler::measure {
namespace {

// Corners of an A4 sheet seen from 25 degrees off straight down, in a 1600 x 1200 photo.
ImageQuad sheet_corners() {
  return clockwise(testing::project_rectangle(210, 297, 1300, 25, 70));
}

// A table of the given mean grey with a smooth random texture (blobs a few px wide, +-amplitude),
// seeded so every run draws the same one.
cv::Mat textured_table(double grey, double amplitude, uint64_t seed, cv::Vec3d tint = {1, 1, 1}) {
  cv::RNG rng(seed);
  cv::Mat noise(300, 400, CV_32F);
  rng.fill(noise, cv::RNG::NORMAL, 0, 1);
  cv::resize(noise, noise, cv::Size(1600, 1200), 0, 0, cv::INTER_CUBIC);
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), 1.5);
  cv::Mat table(1200, 1600, CV_8UC3);
  for (int y = 0; y < table.rows; ++y)
    for (int x = 0; x < table.cols; ++x) {
      const double v = grey + amplitude * noise.at<float>(y, x);
      for (int c = 0; c < 3; ++c)
        table.at<cv::Vec3b>(y, x)[c] = cv::saturate_cast<uchar>(v * tint[c]);
    }
  return table;
}

// Draws a filled polygon anti-aliased (rendered at 8x with sub-pixel vertices).
void fill(cv::Mat& image, const std::vector<cv::Point2d>& polygon, cv::Scalar colour) {
  std::vector<cv::Point> p;
  for (const auto& q : polygon)
    p.emplace_back(int(std::lround(q.x * 8)), int(std::lround(q.y * 8)));
  cv::fillConvexPoly(image, p, colour, cv::LINE_AA, 3);
}

void add_noise(cv::Mat& image, double sigma, uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat noise(image.size(), CV_16SC3);
  rng.fill(noise, cv::RNG::NORMAL, 0, sigma);
  cv::Mat wide;
  image.convertTo(wide, CV_16SC3);
  wide += noise;
  wide.convertTo(image, CV_8UC3);
}

double corner_error(const SheetDetection& det, const ImageQuad& truth) {
  return max_corner_distance(truth, det.corners_in_image);
}

TEST(SheetFinding, WhitePaperOnANearWhiteTexturedTable) {
  // Paper 232, table 222 +- 4: not the brightest region by any threshold that splits the image,
  // only its straight edges tell it apart.
  cv::Mat photo = textured_table(222, 4, 1);
  const ImageQuad truth = sheet_corners();
  fill(photo, {truth.begin(), truth.end()}, cv::Scalar(232, 232, 232));
  add_noise(photo, 1.5, 2);
  const SheetReport r = detect_sheet(photo, {});
  ASSERT_TRUE(r.sheet) << r.reason;
  EXPECT_LT(corner_error(*r.sheet, truth), 1.5);
  EXPECT_GE(r.sheet->confidence, 0.6);
}

TEST(SheetFinding, ACoveredCornerIsWhereTheTwoVisibleSidesMeet) {
  cv::Mat photo = textured_table(90, 6, 3, {0.7, 0.9, 1.1});
  const ImageQuad truth = sheet_corners();
  fill(photo, {truth.begin(), truth.end()}, cv::Scalar(235, 238, 240));
  // A dark round object over corner 2, hiding it and the ends of both sides that meet there.
  cv::circle(photo, cv::Point(int(truth[2].x * 8), int(truth[2].y * 8)), 110 * 8,
             cv::Scalar(40, 30, 90), cv::FILLED, cv::LINE_AA, 3);
  add_noise(photo, 2, 4);
  const SheetReport r = detect_sheet(photo, {});
  ASSERT_TRUE(r.sheet) << r.reason;
  EXPECT_LT(corner_error(*r.sheet, truth), 1.5);
  EXPECT_GE(r.sheet->confidence, 0.6);
}

TEST(SheetFinding, ACardAcrossTheTopSideIsNotTakenForTheSide) {
  // An orange card covers the whole top side (and both its corners): the card's lower edge is a
  // straight bright-inside step with the paper below it, but the card is no table. The sheet may
  // be refused; it must not be reported with corners elsewhere.
  cv::Mat photo = textured_table(150, 5, 5);
  const ImageQuad truth = sheet_corners();
  fill(photo, {truth.begin(), truth.end()}, cv::Scalar(235, 235, 235));
  // The card: the sheet's top side (0-1) widened by 60 px either way, 200 px deep.
  const cv::Point2d along = (truth[1] - truth[0]) / cv::norm(truth[1] - truth[0]);
  const cv::Point2d down(-along.y, along.x);
  fill(photo,
       {truth[0] - 60 * along - 60 * down, truth[1] + 60 * along - 60 * down,
        truth[1] + 60 * along + 140 * down, truth[0] - 60 * along + 140 * down},
       cv::Scalar(20, 110, 240));
  add_noise(photo, 2, 6);
  const SheetReport r = detect_sheet(photo, {});
  if (r.sheet) {
    EXPECT_LT(corner_error(*r.sheet, truth), 0.01 * quad_diagonal(truth));
  }
}

TEST(SheetFinding, PaperInDimLightUnderHeavyGrain) {
  // Dim light: paper 66 on a mottled table of 52, and grain of 22 grey levels per pixel, stronger
  // than the step itself. Pixel by pixel the edge is not there; along the side it is.
  cv::Mat photo = textured_table(52, 6, 11, {0.7, 1.0, 1.3});
  const ImageQuad truth = sheet_corners();
  fill(photo, {truth.begin(), truth.end()}, cv::Scalar(52, 66, 80));
  add_noise(photo, 22, 12);
  const SheetReport r = detect_sheet(photo, {});
  ASSERT_TRUE(r.sheet) << r.reason;
  EXPECT_LT(corner_error(*r.sheet, truth), 2.0);
  EXPECT_GE(r.sheet->confidence, 0.6);
}

// A box lying across side 0-1 and over corner 1: only a short stub of that side shows, beside
// corner 0. On a table nearly as light as the paper.
cv::Mat photo_with_box_over_corner_1(const ImageQuad& truth) {
  cv::Mat photo = textured_table(190, 4, 13);
  fill(photo, {truth.begin(), truth.end()}, cv::Scalar(225, 226, 228));
  const cv::Point2d along = (truth[1] - truth[0]) / cv::norm(truth[1] - truth[0]);
  const cv::Point2d down(-along.y, along.x);
  const cv::Point2d start = truth[0] + 0.12 * cv::norm(truth[1] - truth[0]) * along;
  fill(photo,
       {start - 90 * down, truth[1] + 120 * along - 90 * down, truth[1] + 120 * along + 160 * down,
        start + 160 * down},
       cv::Scalar(20, 90, 230));
  add_noise(photo, 2, 14);
  return photo;
}

TEST(SheetFinding, ASideUnderABoxIsCompletedFromItsStubAndTheThreeOthers) {
  const ImageQuad truth = sheet_corners();
  const SheetReport r = detect_sheet(photo_with_box_over_corner_1(truth), {});
  ASSERT_TRUE(r.sheet) << r.reason;
  EXPECT_LT(corner_error(*r.sheet, truth), 0.004 * quad_diagonal(truth));
  EXPECT_GE(r.sheet->confidence, 0.6);
}

TEST(SheetFinding, TheSamePhotoGetsTheSameConfidenceAtHalfSize) {
  cv::Mat photo = textured_table(120, 8, 7, {0.8, 1.0, 1.2});
  const ImageQuad truth = sheet_corners();
  fill(photo, {truth.begin(), truth.end()}, cv::Scalar(225, 228, 230));
  add_noise(photo, 2, 8);
  cv::Mat half;
  cv::resize(photo, half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  const SheetReport full_report = detect_sheet(photo, {});
  const SheetReport half_report = detect_sheet(half, {});
  ASSERT_TRUE(full_report.sheet) << full_report.reason;
  ASSERT_TRUE(half_report.sheet) << half_report.reason;
  EXPECT_NEAR(full_report.sheet->confidence, half_report.sheet->confidence, 0.1);
}

TEST(SheetFinding, AShiftedQuadScoresBelowTheGate) {
  // The right outline fits with high confidence; the same outline with one side moved 4 % of the
  // diagonal into the paper (where there is no edge) cannot be fitted there, or only poorly.
  cv::Mat photo = textured_table(100, 6, 9);
  const ImageQuad truth = sheet_corners();
  fill(photo, {truth.begin(), truth.end()}, cv::Scalar(230, 230, 230));
  add_noise(photo, 2, 10);
  const cv::Mat gray = luma_image(photo);
  auto confidence_of = [&](const ImageQuad& q) {
    auto fit = fit_quad_sides(gray, photo, q, 3.0);
    if (!fit) return 0.0;
    auto o = orient_sheet(fit->quad, 297.0 / 210.0, photo.size());
    if (!o) return 0.0;
    return sheet_confidence(*fit, o->fit).product();
  };
  EXPECT_GE(confidence_of(truth), 0.9);
  ImageQuad shifted = truth;
  const double shift = 0.04 * quad_diagonal(truth);
  const cv::Point2d d = (truth[2] - truth[1]) / cv::norm(truth[2] - truth[1]);
  const cv::Point2d inward(d.y, -d.x);  // side 1-2 is the right side; inward points left
  shifted[1] += shift * inward;
  shifted[2] += shift * inward;
  EXPECT_LT(confidence_of(shifted), 0.6);
}

}  // namespace
}  // namespace camruler::measure
