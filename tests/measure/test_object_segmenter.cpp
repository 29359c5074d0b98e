// Whole objects from the segmenter on scenes drawn straight down onto an A4 sheet: pale objects,
// multi-coloured ones, holes, cast shadows, objects across the sheet's edge, and its bounds.
#include "camruler/measure/object_segmenter.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <vector>

namespace camruler::measure {
namespace {

constexpr double kPxPerMm = 5.0;
constexpr double kMarginMm = 60.0;

// A photo taken straight down: image pixel = (sheet mm + margin) * kPxPerMm.
struct TopDownScene {
  cv::Mat bgr;
  PlaneHomography sheet_from_image{
      cv::Matx33d(1 / kPxPerMm, 0, -kMarginMm, 0, 1 / kPxPerMm, -kMarginMm, 0, 0, 1)};
  ReferenceSpec reference;

  TopDownScene() {
    const cv::Size size(int((210 + 2 * kMarginMm) * kPxPerMm),
                        int((297 + 2 * kMarginMm) * kPxPerMm));
    bgr = cv::Mat(size, CV_8UC3, cv::Scalar(40, 70, 110));  // a brown table
    fill_rect({105, 148.5}, {210, 297}, 0, cv::Scalar(232, 234, 236));
  }
  cv::Point2d px(const cv::Point2d& mm) const {
    return (mm + cv::Point2d(kMarginMm, kMarginMm)) * kPxPerMm;
  }
  // Paints `colour` where `draw` (drawing 255 on a mask kSuper times finer, in fine pixels)
  // covers, blended by the exact covered fraction of each pixel: OpenCV's own polygon fill
  // includes both end pixels of a span, which would make every object a pixel too large.
  template <typename Draw>
  void paint(const cv::Rect& box_px, const cv::Scalar& colour, Draw draw) {
    constexpr int kSuper = 8;
    const cv::Rect roi = box_px & cv::Rect(cv::Point(0, 0), bgr.size());
    cv::Mat fine = cv::Mat::zeros(roi.height * kSuper, roi.width * kSuper, CV_8U);
    draw(fine, cv::Point2d(roi.tl()), double(kSuper));
    cv::Mat cover;
    cv::resize(fine, cover, roi.size(), 0, 0, cv::INTER_AREA);
    for (int y = 0; y < roi.height; ++y)
      for (int x = 0; x < roi.width; ++x) {
        const float a = cover.at<uchar>(y, x) / 255.f;
        cv::Vec3b& p = bgr.at<cv::Vec3b>(roi.y + y, roi.x + x);
        for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<uchar>(p[c] * (1 - a) + colour[c] * a);
      }
  }
  // Corners in fine-mask pixels: pixel centre (i, j) of the photo covers fine pixels
  // [i * s, (i + 1) * s) whose own centres are at i * s + k + 0.5... so x_fine = (x + 0.5) * s -
  // 0.5.
  static cv::Point to_fine(const cv::Point2d& p_px, const cv::Point2d& origin, double s) {
    const cv::Point2d f = (p_px - origin + cv::Point2d(0.5, 0.5)) * s - cv::Point2d(0.5, 0.5);
    return cv::Point(int(std::round(f.x * 16)), int(std::round(f.y * 16)));
  }
  std::vector<cv::Point2d> rect_corners_px(const cv::Point2d& centre_mm, const cv::Size2d& size_mm,
                                           double angle_deg) const {
    cv::Point2f corners[4];
    cv::RotatedRect(cv::Point2f(px(centre_mm)),
                    cv::Size2f(float(size_mm.width * kPxPerMm), float(size_mm.height * kPxPerMm)),
                    float(angle_deg))
        .points(corners);
    return {corners, corners + 4};
  }
  void fill_rect(const cv::Point2d& centre_mm, const cv::Size2d& size_mm, double angle_deg,
                 const cv::Scalar& colour) {
    const auto corners = rect_corners_px(centre_mm, size_mm, angle_deg);
    std::vector<cv::Point2f> c32(corners.begin(), corners.end());
    const cv::Rect box = cv::boundingRect(c32) + cv::Size(2, 2) - cv::Point(1, 1);
    paint(box, colour, [&](cv::Mat& fine, const cv::Point2d& origin, double s) {
      std::vector<cv::Point> poly;
      for (const auto& c : corners) poly.push_back(to_fine(c, origin, s));
      cv::fillConvexPoly(fine, poly, cv::Scalar(255), cv::LINE_8, 4);
    });
  }
  void fill_circle(const cv::Point2d& centre_mm, double radius_mm, const cv::Scalar& colour) {
    const cv::Point2d c = px(centre_mm);
    const double r = radius_mm * kPxPerMm;
    const cv::Rect box(int(c.x - r) - 2, int(c.y - r) - 2, int(2 * r) + 5, int(2 * r) + 5);
    paint(box, colour, [&](cv::Mat& fine, const cv::Point2d& origin, double s) {
      cv::circle(fine, to_fine(c, origin, s), int(std::round(r * s * 16)), cv::Scalar(255),
                 cv::FILLED, cv::LINE_8, 4);
    });
  }
  // A mask (CV_8U, photo size) of a rectangle, for effects such as shadows.
  cv::Mat rect_mask(const cv::Point2d& centre_mm, const cv::Size2d& size_mm) const {
    cv::Mat mask = cv::Mat::zeros(bgr.size(), CV_8U);
    std::vector<cv::Point> poly;
    for (const auto& c : rect_corners_px(centre_mm, size_mm, 0))
      poly.emplace_back(int(std::round(c.x)), int(std::round(c.y)));
    cv::fillConvexPoly(mask, poly, cv::Scalar(255));
    return mask;
  }
  // The camera's blur and noise, seeded.
  cv::Mat photo() const {
    cv::Mat out;
    cv::GaussianBlur(bgr, out, cv::Size(0, 0), 0.8);
    cv::Mat noise(out.size(), CV_16SC3);
    cv::RNG rng(7);
    rng.fill(noise, cv::RNG::NORMAL, 0, 1.5);
    cv::Mat sum;
    out.convertTo(sum, CV_16SC3);
    sum += noise;
    sum.convertTo(out, CV_8UC3);
    return out;
  }
  std::vector<SegmentedObject> segment() const {
    return segment_objects(photo(), sheet_from_image, reference, SegmenterOptions{});
  }
};

cv::Size2d sorted_size(const SegmentedObject& o) {
  std::vector<cv::Point2f> pts(o.outline_in_sheet.begin(), o.outline_in_sheet.end());
  const cv::RotatedRect r = cv::minAreaRect(pts);
  return {std::max(r.size.width, r.size.height), std::min(r.size.width, r.size.height)};
}

// The scene holds exactly one object, of long x short side within `tolerance_mm`.
void expect_one_object_of_size(const std::vector<SegmentedObject>& objects, double long_mm,
                               double short_mm, double tolerance_mm) {
  ASSERT_EQ(objects.size(), 1u);
  const cv::Size2d size = sorted_size(objects[0]);
  EXPECT_NEAR(size.width, long_mm, tolerance_mm);
  EXPECT_NEAR(size.height, short_mm, tolerance_mm);
}

TEST(ObjectSegmenter, WhiteCardOnWhitePaperIsFoundWholeByItsOutline) {
  TopDownScene scene;
  // Barely darker than the paper, with the thin shadow line its edge casts, and a chip.
  scene.fill_rect({100, 140}, {85.6 + 0.4, 54 + 0.4}, 20, cv::Scalar(200, 200, 202));
  scene.fill_rect({100, 140}, {85.6, 54}, 20, cv::Scalar(226, 228, 230));
  scene.fill_rect({85, 135}, {11, 9}, 20, cv::Scalar(60, 170, 210));
  const auto objects = scene.segment();
  // Its size is the top face, inside the dark rim.
  expect_one_object_of_size(objects, 85.6, 54.0, 0.6);
}

TEST(ObjectSegmenter, PastelNoteAcrossTheSheetEdgeIsFoundWholeByItsColour) {
  TopDownScene scene;
  // A pale yellow sticky note, nearly as bright as the paper, over the sheet's left edge: no
  // closed outline on the paper encloses it, and its colour is too faint for the object
  // threshold.
  scene.fill_rect({28, 120}, {76, 76}, 0, cv::Scalar(185, 228, 236));
  const auto objects = scene.segment();
  expect_one_object_of_size(objects, 76.0, 76.0, 1.0);
}

TEST(ObjectSegmenter, PinkPadOverTheSheetsTopEdgeIsFoundWhole) {
  TopDownScene scene;
  // A light pink pad: its colour is clear, its difference from paper below the object threshold.
  scene.fill_rect({100, 20}, {76, 76}, 0, cv::Scalar(190, 150, 240));
  const auto objects = scene.segment();
  ASSERT_EQ(objects.size(), 1u);
  const cv::Size2d size = sorted_size(objects[0]);
  // Along the sheet's edge its size is exact; across it, the part on the table comes from the
  // coarse GrabCut region, which runs a few millimetres long.
  EXPECT_NEAR(size.height, 76.0, 1.0);
  EXPECT_GT(size.width, 75.0);
  EXPECT_LT(size.width, 82.0);
}

TEST(ObjectSegmenter, MultiColouredCardIsOneObject) {
  TopDownScene scene;
  // Maroon card, a yellow band across its top, a white name strip along its bottom edge (white
  // like the paper) and a photo.
  scene.fill_rect({110, 150}, {85.6, 54}, 0, cv::Scalar(40, 30, 120));
  scene.fill_rect({110, 150 - 27 + 7}, {85.6, 14}, 0, cv::Scalar(40, 200, 230));
  scene.fill_rect({110 + 10, 150 + 27 - 6}, {60, 12}, 0, cv::Scalar(236, 236, 236));
  scene.fill_rect({110 - 30, 152}, {20, 24}, 0, cv::Scalar(120, 150, 200));
  const auto objects = scene.segment();
  expect_one_object_of_size(objects, 85.6, 54.0, 0.5);
}

TEST(ObjectSegmenter, PaleBandAcrossACardDoesNotSplitIt) {
  TopDownScene scene;
  // A light yellow band across the whole card between two maroon parts.
  scene.fill_rect({110, 150}, {85.6, 54}, 0, cv::Scalar(40, 30, 120));
  scene.fill_rect({120, 150}, {12, 54}, 0, cv::Scalar(150, 215, 230));
  const auto objects = scene.segment();
  expect_one_object_of_size(objects, 85.6, 54.0, 0.5);
}

TEST(ObjectSegmenter, TouchingObjectsOfDifferentColourAreSeparated) {
  TopDownScene scene;
  // A red block and a blue one lying against its right side, offset downwards.
  scene.fill_rect({80, 150}, {60, 40}, 0, cv::Scalar(40, 40, 200));
  scene.fill_rect({80 + 30 + 20, 150 + 15}, {40, 30}, 0, cv::Scalar(200, 90, 30));
  auto objects = scene.segment();
  ASSERT_EQ(objects.size(), 2u);
  std::sort(objects.begin(), objects.end(), [](const auto& a, const auto& b) {
    return a.outline_in_sheet[0].x < b.outline_in_sheet[0].x;
  });
  const cv::Size2d red = sorted_size(objects[0]), blue = sorted_size(objects[1]);
  EXPECT_NEAR(red.width, 60.0, 1.0);
  EXPECT_NEAR(red.height, 40.0, 1.0);
  EXPECT_NEAR(blue.width, 40.0, 1.0);
  EXPECT_NEAR(blue.height, 30.0, 1.0);
}

TEST(ObjectSegmenter, WasherIsOneObjectWithItsOuterOutline) {
  TopDownScene scene;
  scene.fill_circle({80, 200}, 15, cv::Scalar(90, 90, 95));
  scene.fill_circle({80, 200}, 6, cv::Scalar(232, 234, 236));
  const auto objects = scene.segment();
  expect_one_object_of_size(objects, 30.0, 30.0, 0.4);
}

TEST(ObjectSegmenter, CastShadowBelongsToNoObject) {
  TopDownScene scene;
  // A soft, sky-tinted shadow falling to the lower right of a green box; its lit side face is a
  // darker green strip along the box's right edge.
  const cv::Mat shadow_mask = scene.rect_mask({112, 160}, {60, 40});
  cv::Mat soft;
  cv::GaussianBlur(shadow_mask, soft, cv::Size(0, 0), 4);
  for (int y = 0; y < soft.rows; ++y)
    for (int x = 0; x < soft.cols; ++x) {
      const float a = soft.at<uchar>(y, x) / 255.f;
      cv::Vec3b& p = scene.bgr.at<cv::Vec3b>(y, x);
      const cv::Vec3f gain(0.62f, 0.55f, 0.50f);  // darker, bluer
      for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<uchar>(p[c] * (1 - a + a * gain[c]));
    }
  scene.fill_rect({100 + 31.5, 150}, {3, 40}, 0, cv::Scalar(90, 150, 100));
  scene.fill_rect({100, 150}, {60, 40}, 0, cv::Scalar(140, 225, 170));
  const auto objects = scene.segment();
  // Its size is the top face and the visible side.
  expect_one_object_of_size(objects, 63.0, 40.0, 0.8);
}

TEST(ObjectSegmenter, ObjectAcrossTheSheetEdgeIsTheSameWhateverTheRngState) {
  TopDownScene scene;
  // A blue ruler lying across the right edge of the sheet onto the table.
  scene.fill_rect({205, 100}, {60, 20}, 0, cv::Scalar(200, 90, 30));
  const cv::Mat photo = scene.photo();
  cv::theRNG().state = 12345;
  const auto first = segment_objects(photo, scene.sheet_from_image, scene.reference, {});
  EXPECT_EQ(cv::theRNG().state, 12345u);  // the caller's generator is left as it was
  cv::theRNG().state = 987654321;
  const auto second = segment_objects(photo, scene.sheet_from_image, scene.reference, {});
  ASSERT_EQ(first.size(), 1u);
  ASSERT_EQ(second.size(), 1u);
  EXPECT_TRUE(first[0].overhangs_sheet);
  EXPECT_EQ(first[0].outline_in_sheet, second[0].outline_in_sheet);
  const cv::Size2d size = sorted_size(first[0]);
  EXPECT_NEAR(size.width, 60.0, 1.0);
  EXPECT_NEAR(size.height, 20.0, 1.0);
}

TEST(ObjectSegmenter, HugeReferenceIsRefusedWithoutAllocatingItsGrid) {
  TopDownScene scene;
  scene.fill_rect({100, 150}, {40, 30}, 0, cv::Scalar(40, 30, 120));
  ReferenceSpec huge;
  huge.short_mm = 50000;
  huge.long_mm = 70710;
  EXPECT_TRUE(segment_objects(scene.photo(), scene.sheet_from_image, huge, {}).empty());
}

}  // namespace
}  // namespace camruler::measure
