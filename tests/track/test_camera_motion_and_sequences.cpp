#include "camruler/synth/track_sequence.h"
#include "camruler/track/camera_motion.h"

#include <gtest/gtest.h>

#include <cmath>

namespace camruler::track {
namespace {

TEST(CameraMotion, RecoversThePanOfGeneratedFrames) {
  synth::TrackSequenceOptions options;
  options.frames = 30;
  const synth::TrackSequence seq = synth::make_track_sequence(options, 11);
  CameraMotionEstimator cmc;
  EXPECT_FALSE(cmc.apply(synth::render_track_frame(seq, 0)).estimated);
  double error_sum = 0;
  for (int f = 1; f < seq.frame_count(); ++f) {
    const CameraMotionReport r = cmc.apply(synth::render_track_frame(seq, f));
    ASSERT_TRUE(r.estimated) << "frame " << f;
    // image = world - camera offset: the image moves by minus the camera's motion.
    const cv::Point2d d = seq.frames[f].camera_offset - seq.frames[f - 1].camera_offset;
    // Half-resolution flow: within half a pixel, a few tenths on average.
    EXPECT_NEAR(r.current_from_previous(0, 2), -d.x, 0.5) << "frame " << f;
    EXPECT_NEAR(r.current_from_previous(1, 2), -d.y, 0.5) << "frame " << f;
    error_sum +=
        std::hypot(r.current_from_previous(0, 2) + d.x, r.current_from_previous(1, 2) + d.y);
    EXPECT_NEAR(r.current_from_previous(0, 0), 1.0, 0.005);
    EXPECT_NEAR(r.current_from_previous(0, 1), 0.0, 0.005);
    EXPECT_GT(r.inliers, 50);
  }
  EXPECT_LT(error_sum / (seq.frame_count() - 1), 0.25);
}

TEST(CameraMotion, EmptyFrameAndSizeChangeGiveIdentity) {
  CameraMotionEstimator cmc;
  EXPECT_FALSE(cmc.apply(cv::Mat()).estimated);
  cv::Mat a(120, 160, CV_8UC1);
  cv::randu(a, 0, 255);
  cmc.apply(a);
  cv::Mat b(100, 100, CV_8UC1);
  cv::randu(b, 0, 255);
  EXPECT_FALSE(cmc.apply(b).estimated);
}

TEST(TrackSequence, TruthIsVisibleAndReproducible) {
  synth::TrackSequenceOptions options;
  options.frames = 60;
  const synth::TrackSequence a = synth::make_track_sequence(options, 5);
  const synth::TrackSequence b = synth::make_track_sequence(options, 5);
  ASSERT_EQ(a.frame_count(), 60);
  int occluded_frames = 0;
  for (int f = 0; f < a.frame_count(); ++f) {
    ASSERT_EQ(a.frames[f].objects.size(), b.frames[f].objects.size());
    occluded_frames += int(a.frames[f].objects.size()) < options.objects;
    for (const synth::TruthBox& t : a.frames[f].objects) {
      EXPECT_GE(t.visibility, options.min_visibility);
      EXPECT_GE(t.box_in_image.x, 0);
      EXPECT_LE(t.box_in_image.x + t.box_in_image.width, options.width);
    }
  }
  EXPECT_GT(occluded_frames, 0) << "the sequence should contain occlusions";
  const cv::Mat frame = synth::render_track_frame(a, 10);
  EXPECT_EQ(frame.size(), cv::Size(options.width, options.height));
  EXPECT_EQ(frame.type(), CV_8UC3);
}

TEST(TrackSequence, NoisyDetectionsFollowTheNoiseModel) {
  const synth::TrackSequence seq = synth::make_track_sequence({}, 3);
  const auto exact = synth::sequence_detections(seq, synth::DetectionNoise::exact(), 1);
  const auto noisy = synth::sequence_detections(seq, synth::DetectionNoise::noisy(), 1);
  int truth = 0, kept = 0, fp = 0;
  for (int f = 0; f < seq.frame_count(); ++f) {
    truth += int(seq.frames[f].objects.size());
    EXPECT_EQ(exact[f].size(), seq.frames[f].objects.size());
    for (const auto& d : noisy[f]) (d.truth_id < 0 ? fp : kept)++;
  }
  EXPECT_NEAR(double(kept) / truth, 0.9, 0.03);
  EXPECT_NEAR(double(fp) / truth, 0.05, 0.02);
}

}  // namespace
}  // namespace camruler::track
