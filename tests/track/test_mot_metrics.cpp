#include "camruler/track/mot_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace camruler::track {
namespace {

MotBox box(int frame, int id, double x) {
  return {frame, id, {x, 0, 10, 10}};
}

TEST(MotMetrics, PerfectTrackingScoresOne) {
  std::vector<MotBox> gt;
  for (int f = 1; f <= 10; ++f) {
    gt.push_back(box(f, 1, 0));
    gt.push_back(box(f, 2, 50));
  }
  std::vector<MotBox> pred = gt;
  for (MotBox& b : pred) b.id += 100;
  const MotReport r = evaluate_mot(gt, pred);
  EXPECT_EQ(r.mota, 1.0);
  EXPECT_EQ(r.idf1, 1.0);
  EXPECT_EQ(r.id_switches, 0);
  EXPECT_EQ(r.mostly_tracked, 2);
  EXPECT_EQ(r.ground_truth_ids, 2);
  EXPECT_EQ(r.predicted_ids, 2);
}

TEST(MotMetrics, SwapCountsTwoSwitchesAndHalvesIdentityMatches) {
  std::vector<MotBox> gt, pred;
  for (int f = 1; f <= 10; ++f) {
    gt.push_back(box(f, 1, 0));
    gt.push_back(box(f, 2, 50));
    const bool swapped = f > 5;
    pred.push_back(box(f, swapped ? 8 : 7, 0));
    pred.push_back(box(f, swapped ? 7 : 8, 50));
  }
  const MotReport r = evaluate_mot(gt, pred);
  EXPECT_EQ(r.id_switches, 2);
  EXPECT_DOUBLE_EQ(r.mota, 1.0 - 2.0 / 20);
  EXPECT_EQ(r.idtp, 10);
  EXPECT_DOUBLE_EQ(r.idf1, 0.5);
}

TEST(MotMetrics, MissesFalsePositivesFragmentationsAndMostlyLost) {
  std::vector<MotBox> gt, pred;
  for (int f = 1; f <= 10; ++f) {
    gt.push_back(box(f, 1, 0));
    gt.push_back(box(f, 2, 100));                                    // never tracked: mostly lost
    if (f != 4 && f != 5 && f != 8) pred.push_back(box(f, 5, 0.5));  // gaps: 2 fragmentations
  }
  pred.push_back(box(3, 9, 300));  // a false positive
  pred.push_back(box(6, 9, 4));    // IoU 6*10/(200-60) = 0.43 < 0.5 with gt 1: unmatched
  const MotReport r = evaluate_mot(gt, pred);
  EXPECT_EQ(r.true_positives, 7);
  EXPECT_EQ(r.false_negatives, 13);
  EXPECT_EQ(r.false_positives, 2);
  EXPECT_EQ(r.id_switches, 0);
  EXPECT_EQ(r.fragmentations, 2);
  EXPECT_EQ(r.mostly_lost, 1);
  EXPECT_EQ(r.partially_tracked, 1);
  EXPECT_DOUBLE_EQ(r.mota, 1.0 - (13.0 + 2.0) / 20);
}

TEST(MotMetrics, KeepsPreviousCorrespondenceWhenStillValid) {
  // Two predictions overlap gt 1 in frame 2; the one matched in frame 1 keeps it even though the
  // other overlaps more, so there is no switch.
  std::vector<MotBox> gt = {box(1, 1, 0), box(2, 1, 0)};
  std::vector<MotBox> pred = {box(1, 3, 0), box(2, 3, 2), box(2, 4, 0)};
  const MotReport r = evaluate_mot(gt, pred);
  EXPECT_EQ(r.id_switches, 0);
  EXPECT_EQ(r.false_positives, 1);
}

}  // namespace
}  // namespace camruler::track

namespace camruler::track {
namespace {

// HOTA figures worked out by hand from TrackEval's definitions.
TEST(MotMetrics, HotaOfPerfectSwappedAndShiftedTracking) {
  std::vector<MotBox> gt, perfect, swapped, shifted;
  for (int f = 1; f <= 10; ++f) {
    gt.push_back(box(f, 1, 0));
    gt.push_back(box(f, 2, 50));
    perfect.push_back(box(f, 7, 0));
    perfect.push_back(box(f, 8, 50));
    swapped.push_back(box(f, f > 5 ? 8 : 7, 0));
    swapped.push_back(box(f, f > 5 ? 7 : 8, 50));
    // IoU 0.62 (height 6.2 of 10): matched for alpha 0.05 ... 0.60, 12 of the 19 alphas.
    shifted.push_back({f, 7, {0, 0, 10, 6.2}});
    shifted.push_back({f, 8, {50, 0, 10, 6.2}});
  }
  const MotReport p = evaluate_mot(gt, perfect);
  EXPECT_NEAR(p.hota, 1.0, 1e-12);
  EXPECT_NEAR(p.loca, 1.0, 1e-12);
  // Every pair of identities shares 5 of 10 frames: A = 5 / (10 + 10 - 5) = 1/3 for each match.
  const MotReport s = evaluate_mot(gt, swapped);
  EXPECT_NEAR(s.deta, 1.0, 1e-12);
  EXPECT_NEAR(s.assa, 1.0 / 3, 1e-12);
  EXPECT_NEAR(s.hota, std::sqrt(1.0 / 3), 1e-12);
  const MotReport h = evaluate_mot(gt, shifted);
  EXPECT_NEAR(h.hota, 12.0 / 19, 1e-12);
  EXPECT_NEAR(h.deta, 12.0 / 19, 1e-12);
  EXPECT_NEAR(h.loca, (12 * 0.62 + 7 * 1.0) / 19, 1e-9);  // TrackEval: LocA 1 where TP = 0
}

}  // namespace
}  // namespace camruler::track
