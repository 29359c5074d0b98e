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
  for (const char* bad : {"", "a9", "0x10", "-5x10", "disc:", "disc:abc", "10x", "1e9x10"}) {
    std::string error;
    EXPECT_FALSE(parse_reference_spec(bad, &error)) << bad;
    EXPECT_NE(error.find("use a4"), std::string::npos) << bad;
  }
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
