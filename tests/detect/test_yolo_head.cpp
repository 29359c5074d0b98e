#include "camruler/detect/yolo_head.h"

#include <gtest/gtest.h>

#include <cmath>

namespace camruler::detect {
namespace {

// One level of H x W cells with reg_max bins and nc classes, all logits -20 (no detection).
struct Level {
  int h, w, reg_max, nc;
  std::vector<float> data;
  Level(int h_, int w_, int r, int c)
      : h(h_), w(w_), reg_max(r), nc(c), data(std::size_t(4 * r + c) * h_ * w_, -20.0f) {}
  float& at(int channel, int y, int x) { return data[(std::size_t(channel) * h + y) * w + x]; }
};

TEST(DecodeHead, DflExpectationAnchorAndStride) {
  Level level(3, 4, 4, 2);
  // Cell (x 2, y 1) at stride 8: anchor (2.5, 1.5) cells = (20, 12) px.
  // Bins: left and top all-equal (expectation 1.5); right peaked on bin 3 by logits (0, 0, 0, ln 5)
  // -> probabilities (1, 1, 1, 5) / 8 -> expectation (0 + 1 + 2 + 15) / 8 = 2.25;
  // bottom on bin 0 only (logit gap 40: expectation ~0).
  for (int i = 0; i < 4; ++i) {
    level.at(0 * 4 + i, 1, 2) = 0.0f;
    level.at(1 * 4 + i, 1, 2) = 0.0f;
    level.at(2 * 4 + i, 1, 2) = i == 3 ? std::log(5.0f) : 0.0f;
    level.at(3 * 4 + i, 1, 2) = i == 0 ? 20.0f : -20.0f;
  }
  level.at(16 + 1, 1, 2) = 2.0f;  // class 1 logit 2 -> score sigmoid(2)
  level.at(16 + 0, 1, 2) = 1.0f;
  const auto c = decode_head({{level.data.data(), 3, 4, 8}}, 2, 4, {0.25f, 0.25f});
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].class_id, 1);
  EXPECT_NEAR(c[0].score, 1 / (1 + std::exp(-2.0)), 1e-6);
  EXPECT_NEAR(c[0].box.x, (2.5 - 1.5) * 8, 1e-4);
  EXPECT_NEAR(c[0].box.y, (1.5 - 1.5) * 8, 1e-4);
  EXPECT_NEAR(c[0].box.x + c[0].box.width, (2.5 + 2.25) * 8, 1e-4);
  EXPECT_NEAR(c[0].box.y + c[0].box.height, 1.5 * 8, 1e-4);
}

TEST(DecodeHead, PerClassThresholdGatesOnlyThatClass) {
  Level level(1, 2, 1, 2);  // reg_max 1: a side's distance is its value directly
  for (int k = 0; k < 4; ++k) {
    level.at(k, 0, 0) = 0.5f;
    level.at(k, 0, 1) = 0.5f;
  }
  level.at(4, 0, 0) = 0.0f;  // cell 0: class 0 at 0.5
  level.at(5, 0, 1) = 0.0f;  // cell 1: class 1 at 0.5
  EXPECT_EQ(decode_head({{level.data.data(), 1, 2, 32}}, 2, 1, {0.25f, 0.25f}).size(), 2u);
  const auto gated = decode_head({{level.data.data(), 1, 2, 32}}, 2, 1, {0.6f, 0.25f});
  ASSERT_EQ(gated.size(), 1u);
  EXPECT_EQ(gated[0].class_id, 1);
  EXPECT_NEAR(gated[0].box.x, 32, 1e-4);  // (1.5 - 0.5) * 32
  EXPECT_NEAR(gated[0].box.width, 32, 1e-4);
}

TEST(DecodeOutput, CenterSizeToCorners) {
  // [4 + 2, 3]: anchor 1 is class 0 at 0.9; the others are below the threshold.
  const std::vector<float> d = {10, 50, 0, 10,   40,   0,    4,    20,   0,
                                4,  10, 0, 0.1f, 0.9f, 0.2f, 0.0f, 0.3f, 0.1f};
  const auto c = decode_output(d.data(), 3, 2, {0.25f, 0.25f});
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].class_id, 0);
  EXPECT_FLOAT_EQ(c[0].score, 0.9f);
  EXPECT_DOUBLE_EQ(c[0].box.x, 40);
  EXPECT_DOUBLE_EQ(c[0].box.y, 35);
  EXPECT_DOUBLE_EQ(c[0].box.width, 20);
  EXPECT_DOUBLE_EQ(c[0].box.height, 10);
}

}  // namespace
}  // namespace camruler::detect
