// The dataset check of `camruler eval detect` (eval/sheet_label_check.h).
#include "camruler/eval/sheet_label_check.h"

#include <gtest/gtest.h>

#include <cmath>

namespace camruler::eval {
namespace {

TEST(SheetLabelCheck, FlagsSheetLabelsOfTheWrongShapeOnly) {
  SheetLabelCheck check({0}, std::sqrt(2.0), 0.15);
  check.add("a.txt", 1, 0, cv::Rect2d(0, 0, 100, 141.4));  // an A4 sheet, upright
  check.add("a.txt", 2, 0, cv::Rect2d(0, 0, 141.4, 100));  // lying
  check.add("a.txt", 3, 0, cv::Rect2d(0, 0, 100, 100));    // a square: not a sheet's shape
  check.add("a.txt", 4, 1, cv::Rect2d(0, 0, 100, 100));    // another class
  check.add("a.txt", 5, 0, cv::Rect2d(0, 0, 0, 100));      // no area: not judged
  EXPECT_EQ(check.sheet_labels(), 3);
  ASSERT_EQ(check.flagged().size(), 1u);
  EXPECT_EQ(check.flagged()[0].label_file, "a.txt");
  EXPECT_EQ(check.flagged()[0].line, 3);
  EXPECT_DOUBLE_EQ(check.flagged()[0].aspect, 1.0);
  EXPECT_DOUBLE_EQ(check.flagged()[0].deviation, 1 - 1 / std::sqrt(2.0));
}

}  // namespace
}  // namespace camruler::eval
