// The tracking evaluation on generated sequences (eval/track_sequence_run.h) and the sums over
// several sequences (eval/mot_tally.h).
#include "camruler/eval/mot_tally.h"
#include "camruler/eval/track_benchmark_checks.h"
#include "camruler/eval/track_sequence_run.h"
#include "camruler/synth/track_sequence.h"

#include <gtest/gtest.h>

namespace camruler::eval {
namespace {

using track::TrackerConfig;

// The pipeline on one generated sequence (the full figures come from `camruler eval track
// --synthetic`): camera-motion compensation must cut ID switches.
TEST(SequenceEvaluation, BotSortBeatsByteTrackUnderCameraMotion) {
  synth::TrackSequenceOptions options;
  options.frames = 200;
  const synth::TrackSequence seq = synth::make_track_sequence(options, 1000);
  const auto dets = synth::sequence_detections(seq, synth::DetectionNoise::exact(), 1);
  const SequenceRun byte = run_on_sequence(seq, dets, TrackerConfig::bytetrack(), false);
  const SequenceRun bot = run_on_sequence(seq, dets, TrackerConfig::botsort(), true);
  EXPECT_GT(byte.report.mota, 0.9);
  EXPECT_GT(bot.report.mota, 0.95);
  EXPECT_LT(2 * bot.report.id_switches, byte.report.id_switches);
  EXPECT_GT(bot.report.idf1, byte.report.idf1);
}

TEST(SequenceEvaluation, TruthAndDetectionsKeepFramesAndIds) {
  synth::TrackSequenceOptions options;
  options.frames = 5;
  const synth::TrackSequence seq = synth::make_track_sequence(options, 3);
  const auto truth = sequence_truth(seq);
  std::size_t boxes = 0;
  for (const auto& frame : seq.frames) boxes += frame.objects.size();
  ASSERT_EQ(truth.size(), boxes);
  EXPECT_EQ(truth.front().frame, 1);
  EXPECT_EQ(truth.back().frame, 5);
  const auto detections = to_detections({{cv::Rect2d(1, 2, 3, 4), 0.5f, 7}});
  ASSERT_EQ(detections.size(), 1u);
  EXPECT_EQ(detections[0].box_in_image, cv::Rect2d(1, 2, 3, 4));
  EXPECT_EQ(detections[0].class_name, "object");
  EXPECT_FLOAT_EQ(detections[0].score, 0.5f);
}

track::MotReport report(int gt, int pred, int tp, int fp, int fn, int idsw, int idtp, double motp,
                        double hota) {
  track::MotReport r;
  r.frames = 10;
  r.ground_truth_boxes = gt;
  r.predicted_boxes = pred;
  r.true_positives = tp;
  r.false_positives = fp;
  r.false_negatives = fn;
  r.id_switches = idsw;
  r.idtp = idtp;
  r.motp = motp;
  r.hota = hota;
  return r;
}

TEST(MotTally, SumsCountsAndRecomputesRatiosFromTheSums) {
  MotTally tally;
  tally.add(report(100, 90, 80, 10, 20, 2, 70, 0.8, 0.6));
  tally.add(report(300, 300, 290, 10, 10, 4, 280, 0.9, 0.8));
  const track::MotReport t = tally.total();
  EXPECT_EQ(tally.sequences(), 2);
  EXPECT_EQ(t.frames, 20);
  EXPECT_EQ(t.true_positives, 370);
  EXPECT_DOUBLE_EQ(t.mota, 1.0 - (30 + 20 + 6) / 400.0);
  EXPECT_DOUBLE_EQ(t.precision, 370 / 390.0);
  EXPECT_DOUBLE_EQ(t.recall, 370 / 400.0);
  EXPECT_DOUBLE_EQ(t.idf1, 2.0 * 350 / 790.0);
  EXPECT_DOUBLE_EQ(t.motp, (0.8 * 80 + 0.9 * 290) / 370);  // weighted by matches
  EXPECT_DOUBLE_EQ(t.hota, 0.7);                           // mean over sequences
}

TEST(MotTally, NothingAddedIsAllZero) {
  const track::MotReport t = MotTally().total();
  EXPECT_EQ(t.mota, 0);
  EXPECT_EQ(t.ground_truth_boxes, 0);
}

TEST(TrackBenchmarkChecks, NamesEachCheckAndJudgesItsThreshold) {
  TrackBenchmarkReports reports;
  reports[0][0].mota = 0.95, reports[0][1].mota = 0.89;  // exact: botsort misses 0.9
  reports[1][0].mota = 0.80, reports[1][1].mota = 0.76;
  reports[0][0].id_switches = 10, reports[0][1].id_switches = 5;
  reports[1][0].id_switches = 10, reports[1][1].id_switches = 6;
  const auto checks = track_benchmark_checks(reports);
  ASSERT_EQ(checks.size(), 6u);
  EXPECT_EQ(checks[0].what, "exact: botsort ID switches 5 <= half of bytetrack's 10");
  EXPECT_TRUE(checks[0].pass);
  EXPECT_EQ(checks[2].what, "exact: botsort MOTA 0.890 >= 0.90");
  EXPECT_FALSE(checks[2].pass);
  EXPECT_FALSE(checks[3].pass);  // noisy: 6 > half of 10
  EXPECT_TRUE(checks[4].pass);
  EXPECT_TRUE(checks[5].pass);
}

}  // namespace
}  // namespace camruler::eval
