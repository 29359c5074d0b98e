// The --class-conf parser (detect/class_gate.h) and the annotated copy of `camruler detect`
// (detect/detection_drawing.h).
#include "camruler/detect/class_gate.h"
#include "camruler/detect/detection_drawing.h"

#include <gtest/gtest.h>

namespace camruler::detect {
namespace {

TEST(ClassGate, NameBeforeTheLastEqualsSignAndANumberAfterIt) {
  auto gate = parse_class_gate("A4_Sheet=0.6");
  ASSERT_TRUE(gate);
  EXPECT_EQ(gate->first, "A4_Sheet");
  EXPECT_FLOAT_EQ(gate->second, 0.6f);
  auto odd = parse_class_gate("a=b=0.25");
  ASSERT_TRUE(odd);
  EXPECT_EQ(odd->first, "a=b");
  EXPECT_FLOAT_EQ(odd->second, 0.25f);
  for (const char* bad : {"", "0.5", "=0.5", "cup=", "cup=high", "cup=1e99"})
    EXPECT_FALSE(parse_class_gate(bad)) << bad;
}

TEST(DetectionDrawing, DrawsOnACopyOnly) {
  const cv::Mat photo(200, 300, CV_8UC3, cv::Scalar(0, 0, 0));
  Detection d;
  d.box_in_image = cv::Rect2d(50, 60, 100, 80);
  d.class_id = 1;
  d.class_name = "cup";
  d.score = 0.9f;
  const cv::Mat drawn = draw_detections(photo, {d});
  EXPECT_EQ(cv::countNonZero(photo.reshape(1)), 0);
  EXPECT_EQ(drawn.size(), photo.size());
  // The box's left edge is drawn in the class's colour (67, 231, 197) for class 1.
  EXPECT_EQ(drawn.at<cv::Vec3b>(100, 50), cv::Vec3b(67, 231, 197));
  EXPECT_EQ(drawn.at<cv::Vec3b>(100, 100), cv::Vec3b(0, 0, 0));  // inside stays untouched
}

}  // namespace
}  // namespace camruler::detect
