#include "camruler/plane/board_difference.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace camruler::plane {
namespace {

// Evidence maps of a board with 10 px squares: a shadow over x, y in [10, 40) that halves both
// kinds of square, and beside it, x in [40, 60), a grey object's face that looks like the light
// squares at 0.64 of their brightness but is far brighter than the dark ones (no evidence there).
ShadowEvidence shadow_beside_grey_face() {
  ShadowEvidence e;
  e.log_gain.create(60, 70, CV_32F);
  e.square.create(60, 70, CV_8U);
  const float none = std::numeric_limits<float>::quiet_NaN();
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 70; ++x) {
      const bool dark = (x / 10 + y / 10) % 2 == 0;
      e.square.at<uint8_t>(y, x) = dark ? ShadowEvidence::kDark : ShadowEvidence::kLight;
      float g = none;
      if (y >= 10 && y < 40 && x >= 10 && x < 40) g = float(std::log(0.5));
      if (y >= 10 && y < 40 && x >= 40 && x < 60 && !dark) g = float(std::log(0.64));
      e.log_gain.at<float>(y, x) = g;
    }
  return e;
}

TEST(CastShadowPixels, TheShadowIsFoundAndTheGreyFaceIsNot) {
  const cv::Mat shadow = cast_shadow_pixels(shadow_beside_grey_face(), 13, 1);
  ASSERT_EQ(shadow.size(), cv::Size(70, 60));
  const int in_shadow = cv::countNonZero(shadow(cv::Rect(10, 10, 30, 30)));
  EXPECT_GE(in_shadow, 30 * 30 * 95 / 100) << in_shadow;
  EXPECT_EQ(cv::countNonZero(shadow(cv::Rect(41, 10, 19, 30))), 0);
  EXPECT_EQ(cv::countNonZero(shadow(cv::Rect(0, 45, 70, 15))), 0);  // the plain board
}

TEST(CastShadowPixels, OneKindOfSquareDarkenedAloneIsNoShadow) {
  // Only the light squares darkened (what a grey object's face looks like): nothing is found.
  ShadowEvidence e = shadow_beside_grey_face();
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 70; ++x)
      if (e.square.at<uint8_t>(y, x) == ShadowEvidence::kDark)
        e.log_gain.at<float>(y, x) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(cv::countNonZero(cast_shadow_pixels(e, 13, 1)), 0);
}

}  // namespace
}  // namespace camruler::plane
