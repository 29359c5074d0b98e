#include "camruler/detect/nms.h"

#include <gtest/gtest.h>

#include <random>

namespace camruler::detect {
namespace {

TEST(BoxIou, KnownOverlaps) {
  EXPECT_DOUBLE_EQ(box_iou({0, 0, 10, 10}, {0, 0, 10, 10}), 1.0);
  EXPECT_DOUBLE_EQ(box_iou({0, 0, 10, 10}, {5, 0, 10, 10}), 50.0 / 150);
  EXPECT_DOUBLE_EQ(box_iou({0, 0, 10, 10}, {10, 0, 10, 10}), 0.0);
  EXPECT_DOUBLE_EQ(box_iou({0, 0, 0, 10}, {0, 0, 10, 10}), 0.0);
}

TEST(Nms, SuppressesOnlyAboveTheThresholdAndWithinAClass) {
  std::vector<Candidate> c = {
      {{0, 0, 10, 10}, 0.9f, 0},
      {{1, 0, 10, 10}, 0.8f, 0},  // IoU 90/110 = 0.818 with the first: suppressed at 0.7
      {{5, 0, 10, 10}, 0.7f, 0},  // IoU 1/3: kept
      {{1, 0, 10, 10}, 0.6f, 1},  // other class: kept
  };
  NmsOptions o;
  EXPECT_EQ(nms(c, o), (std::vector<int>{0, 2, 3}));
  o.agnostic = true;
  EXPECT_EQ(nms(c, o), (std::vector<int>{0, 2}));
  o.agnostic = false;
  o.iou_threshold = 0.9f;
  EXPECT_EQ(nms(c, o), (std::vector<int>{0, 1, 2, 3}));
  o.max_keep = 2;
  EXPECT_EQ(nms(c, o), (std::vector<int>{0, 1}));
}

TEST(Nms, IsIdempotent) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(0, 200), size(5, 60);
  std::uniform_real_distribution<float> score(0, 1);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Candidate> c;
    for (int i = 0; i < 100; ++i) {
      c.push_back({{pos(rng), pos(rng), size(rng), size(rng)}, score(rng), i % 3});
    }
    NmsOptions o;
    o.iou_threshold = 0.5f;
    const std::vector<int> once = nms(c, o);
    ASSERT_FALSE(once.empty());
    std::vector<Candidate> kept;
    for (int k : once) kept.push_back(c[std::size_t(k)]);
    const std::vector<int> twice = nms(kept, o);
    ASSERT_EQ(twice.size(), kept.size());
    for (std::size_t i = 0; i < twice.size(); ++i) EXPECT_EQ(twice[i], int(i));
    // Kept same-class boxes never overlap beyond the threshold.
    for (std::size_t i = 0; i < kept.size(); ++i) {
      for (std::size_t j = i + 1; j < kept.size(); ++j) {
        if (kept[i].class_id == kept[j].class_id) {
          EXPECT_LE(box_iou(kept[i].box, kept[j].box), 0.5);
        }
      }
    }
  }
}

}  // namespace
}  // namespace camruler::detect
