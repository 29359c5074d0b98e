// The margin between two nested sheet outlines: table texture beyond the paper's true side is
// told from paper around an object lying on the sheet.
#include "camruler/measure/sheet_outline_margin.h"

#include <opencv2/imgproc.hpp>

#include <gtest/gtest.h>

#include <vector>

namespace camruler::measure {
namespace {

// A grey table with dark specks, and a white sheet on it.
cv::Mat speckled_table_with_sheet(const ImageQuad& sheet) {
  cv::Mat luma(600, 800, CV_8UC1, cv::Scalar(150));
  cv::RNG rng(3);
  for (int i = 0; i < 3000; ++i)
    cv::circle(luma, cv::Point(rng.uniform(0, 800), rng.uniform(0, 600)), rng.uniform(1, 4),
               cv::Scalar(60), cv::FILLED);
  std::vector<cv::Point> p;
  for (const auto& c : sheet) p.emplace_back(int(c.x), int(c.y));
  cv::fillConvexPoly(luma, p, cv::Scalar(235));
  return luma;
}

const ImageQuad kSheet{{{200, 100}, {600, 120}, {590, 500}, {190, 480}}};

TEST(SheetOutlineMargin, AnOutlineReachingOverTheTableIsTold) {
  const cv::Mat luma = speckled_table_with_sheet(kSheet);
  // The left side moved 40 px out onto the table.
  ImageQuad outer = kSheet;
  outer[0].x -= 40;
  outer[3].x -= 40;
  EXPECT_TRUE(margin_is_table(luma, 1.0, kSheet, outer));
}

TEST(SheetOutlineMargin, PaperAroundAnObjectIsNotTable) {
  cv::Mat luma = speckled_table_with_sheet(kSheet);
  // A dark card on the sheet, as dark as the table: its outline lies inside the sheet's.
  const ImageQuad card{{{300, 200}, {450, 205}, {447, 300}, {297, 295}}};
  std::vector<cv::Point> p;
  for (const auto& c : card) p.emplace_back(int(c.x), int(c.y));
  cv::fillConvexPoly(luma, p, cv::Scalar(150));
  EXPECT_FALSE(margin_is_table(luma, 1.0, card, kSheet));
  // Nor is the paper's own margin when the inner outline is the sheet less a strip of paper.
  ImageQuad narrower = kSheet;
  narrower[0].x += 40;
  narrower[3].x += 40;
  EXPECT_FALSE(margin_is_table(luma, 1.0, narrower, kSheet));
}

}  // namespace
}  // namespace camruler::measure
