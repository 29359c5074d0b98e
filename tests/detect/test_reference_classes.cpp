#include "camruler/detect/reference_classes.h"

#include <gtest/gtest.h>

namespace camruler::detect {
namespace {

TEST(ReferenceClasses, DefaultNamesIgnoreCase) {
  EXPECT_TRUE(is_reference_class("A4_Sheet"));
  EXPECT_TRUE(is_reference_class("A4_SHEET"));
  EXPECT_TRUE(is_reference_class("Paper"));
  EXPECT_FALSE(is_reference_class("Object"));
  EXPECT_FALSE(is_reference_class("sheets"));
  EXPECT_TRUE(is_reference_class("card", {"card"}));
}

TEST(ReferenceClasses, SplitKeepsOrder) {
  const std::vector<Detection> d = {{{0, 0, 1, 1}, 1, "Object", 0.9f},
                                    {{0, 0, 1, 1}, 0, "A4_Sheet", 0.8f},
                                    {{0, 0, 1, 1}, 1, "Object", 0.7f}};
  const SplitDetections s = split_reference_detections(d);
  ASSERT_EQ(s.references.size(), 1u);
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_FLOAT_EQ(s.objects[0].score, 0.9f);
  EXPECT_FLOAT_EQ(s.objects[1].score, 0.7f);
}

}  // namespace
}  // namespace camruler::detect
