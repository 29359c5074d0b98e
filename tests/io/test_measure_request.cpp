#include "camruler/io/measure_request.h"

#include <gtest/gtest.h>

namespace camruler::io {
namespace {

std::string error_of(const MeasureRequestText& text) {
  auto parsed = parse_measure_request(text);
  if (auto* e = std::get_if<std::string>(&parsed)) return *e;
  return {};
}

TEST(ParseMeasureRequest, TurnsTheWrittenOptionsIntoMeasureOptions) {
  MeasureRequestText text;
  text.reference = "disc:24.75@right";
  text.units = "cm";
  text.method = "bbox";
  text.min_confidence = 0.5;
  text.object_height_mm = 12;
  text.boxes = {"10,20,300,400"};
  text.keep_image = true;
  auto parsed = parse_measure_request(text);
  ASSERT_TRUE(std::holds_alternative<MeasureRequest>(parsed)) << error_of(text);
  const MeasureRequest& r = std::get<MeasureRequest>(parsed);
  EXPECT_EQ(r.unit, LengthUnit::kCentimetre);
  EXPECT_EQ(r.photo.measure.method, measure::MeasureMethod::kBbox);
  EXPECT_DOUBLE_EQ(r.photo.measure.min_confidence, 0.5);
  ASSERT_TRUE(r.photo.measure.object_height_mm);
  EXPECT_DOUBLE_EQ(*r.photo.measure.object_height_mm, 12);
  EXPECT_FALSE(r.photo.measure.focal_px);
  ASSERT_EQ(r.photo.measure.object_boxes_in_image.size(), 1u);
  EXPECT_EQ(r.photo.measure.object_boxes_in_image[0], cv::Rect2d(10, 20, 300, 400));
  EXPECT_TRUE(r.photo.keep_image);
  EXPECT_FALSE(r.photo.full_resolution);
  EXPECT_FALSE(r.detector);
}

TEST(ParseMeasureRequest, EachBadValueIsOneSentence) {
  MeasureRequestText text;
  text.units = "furlong";
  EXPECT_EQ(error_of(text), "unknown unit 'furlong': use mm, cm or in");
  text = {};
  text.method = "guess";
  EXPECT_EQ(error_of(text), "unknown method 'guess': use plane or bbox");
  text = {};
  text.boxes = {"1,2,3"};
  EXPECT_EQ(error_of(text),
            "--box '1,2,3' is not a box: give X,Y,W,H in pixels, e.g. --box 1200,2400,900,1400");
  text = {};
  text.detector = "magic";
  EXPECT_EQ(error_of(text), "unknown detector 'magic': use yolo or none");
  text = {};
  text.detector = "yolo";
  EXPECT_EQ(error_of(text), "--detector yolo needs --model FILE (a YOLO detect ONNX export)");
  text = {};
  text.reference = "napkin";
  EXPECT_FALSE(error_of(text).empty());
  text = {};
  text.min_confidence = 2;
  EXPECT_FALSE(error_of(text).empty());
}

TEST(ParseMeasureRequest, AModelMeansTheDetectorUnlessItIsSwitchedOff) {
  MeasureRequestText text;
  text.model_path = "m.onnx";
  text.imgsz = 480;
  auto parsed = parse_measure_request(text);
  ASSERT_TRUE(std::holds_alternative<MeasureRequest>(parsed));
  const auto& detector = std::get<MeasureRequest>(parsed).detector;
  ASSERT_TRUE(detector);
  EXPECT_EQ(detector->model_path, "m.onnx");
  EXPECT_EQ(detector->input_size, 480);
  text.detector = "none";
  parsed = parse_measure_request(text);
  ASSERT_TRUE(std::holds_alternative<MeasureRequest>(parsed));
  EXPECT_FALSE(std::get<MeasureRequest>(parsed).detector);
}

}  // namespace
}  // namespace camruler::io
