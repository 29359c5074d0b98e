#include "camruler/core/reference_spec.h"
#include "camruler/core/units.h"

#include <gtest/gtest.h>

namespace camruler {

TEST(ReferenceSpec, NamedSizes) {
  auto a4 = parse_reference_spec("A4");
  ASSERT_TRUE(a4);
  EXPECT_DOUBLE_EQ(a4->short_mm, 210.0);
  EXPECT_DOUBLE_EQ(a4->long_mm, 297.0);
  auto card = parse_reference_spec("card");
  ASSERT_TRUE(card);
  EXPECT_DOUBLE_EQ(card->short_mm, 53.98);
  EXPECT_DOUBLE_EQ(card->long_mm, 85.60);
  EXPECT_DOUBLE_EQ(parse_reference_spec("letter")->long_mm, 279.4);
}

TEST(ReferenceSpec, CustomSizeAnyOrder) {
  auto r = parse_reference_spec("150x100");
  ASSERT_TRUE(r);
  EXPECT_DOUBLE_EQ(r->short_mm, 100.0);
  EXPECT_DOUBLE_EQ(r->long_mm, 150.0);
  EXPECT_FALSE(r->is_disc());
}

TEST(ReferenceSpec, Disc) {
  auto r = parse_reference_spec("disc:24.26");
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->is_disc());
  EXPECT_DOUBLE_EQ(r->short_mm, 24.26);
}

TEST(ReferenceSpec, RejectsNonsenseWithASentence) {
  for (const char* bad : {"", "a9", "0x10", "-5x10", "disc:", "disc:abc", "10x", "nanx10"}) {
    std::string error;
    EXPECT_FALSE(parse_reference_spec(bad, &error)) << bad;
    EXPECT_NE(error.find("use a4"), std::string::npos) << bad;
  }
}

// The working grids are sized from the reference: a side over 2 m is refused with its own reason.
TEST(ReferenceSpec, SidesAreAtMostTwoMetres) {
  EXPECT_TRUE(parse_reference_spec("2000x1000"));
  for (const char* big : {"2000.5x10", "5000x7071", "1e9x10", "disc:2001"}) {
    std::string error;
    EXPECT_FALSE(parse_reference_spec(big, &error)) << big;
    EXPECT_NE(error.find("at most 2000 mm"), std::string::npos) << big << ": " << error;
  }
}

TEST(ReferenceSpec, DiscPositions) {
  auto right = parse_reference_spec("disc:24.75@right");
  ASSERT_TRUE(right);
  EXPECT_DOUBLE_EQ(right->short_mm, 24.75);
  EXPECT_EQ(right->disc_position, DiscPosition::kRight);
  EXPECT_EQ(parse_reference_spec("disc:20@Top-Left")->disc_position, DiscPosition::kTopLeft);
  EXPECT_EQ(parse_reference_spec("disc:20@smallest")->disc_position, DiscPosition::kSmallest);
  EXPECT_EQ(parse_reference_spec("disc:20")->disc_position, DiscPosition::kAny);
  auto at = parse_reference_spec("disc:20@1200,830.5");
  ASSERT_TRUE(at);
  EXPECT_EQ(at->disc_position, DiscPosition::kAtPixel);
  EXPECT_DOUBLE_EQ(at->disc_at_x_px, 1200);
  EXPECT_DOUBLE_EQ(at->disc_at_y_px, 830.5);
  EXPECT_EQ(disc_position_name(DiscPosition::kBottomRight), "bottom-right");
  for (const char* bad :
       {"disc:20@", "disc:20@middle", "disc:20@1,", "disc:20@-1,5", "disc:@left"}) {
    std::string error;
    EXPECT_FALSE(parse_reference_spec(bad, &error)) << bad;
    EXPECT_FALSE(error.empty()) << bad;
  }
  std::string error;
  parse_reference_spec("disc:20@middle", &error);
  EXPECT_NE(error.find("top-left"), std::string::npos) << error;
}

TEST(Units, Conversion) {
  EXPECT_DOUBLE_EQ(from_mm(25.4, LengthUnit::kInch), 1.0);
  EXPECT_DOUBLE_EQ(from_mm(15.0, LengthUnit::kCentimetre), 1.5);
  EXPECT_DOUBLE_EQ(area_from_mm2(100.0, LengthUnit::kCentimetre), 1.0);
  EXPECT_EQ(parse_length_unit("in"), LengthUnit::kInch);
  EXPECT_FALSE(parse_length_unit("km"));
  EXPECT_EQ(unit_suffix(LengthUnit::kCentimetre), "cm");
}

}  // namespace camruler
