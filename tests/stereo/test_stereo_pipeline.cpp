// StereoPipeline: frame pairs in, per-object results out. Generated pairs with known disparity
// (exact geometry: the pinhole model's f B / d of the match's own disparity; tolerances on what
// the matcher finds in rendered images), ids from the supplied boxes or the tracker, the
// first frame's checks, smoothing, and the detectors' look-ahead (with ../shared's model).
#include "camruler/stereo/board_calibration.h"
#include "camruler/stereo/stereo_pipeline.h"
#include "camruler/synth/stereo_scene.h"
#include "stereo_test_images.h"

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <set>

namespace camruler::stereo {
namespace {

using test_images::shifted;
using test_images::texture;

constexpr double kFocal = 500, kBaseline = 60;

struct Pair {
  cv::Mat left, right;  // BGR
};

// A textured background at 4 px disparity with a textured object at `disparity` in `where`.
Pair object_pair(cv::Rect where, double disparity, uint64_t seed = 1) {
  const cv::Mat background = texture({320, 240}, seed), object = texture({320, 240}, seed + 1);
  cv::Mat left = background.clone(), right = shifted(background, 4);
  object(where).copyTo(left(where));
  const cv::Rect at_right = where - cv::Point(int(std::floor(disparity)), 0);
  const cv::Mat moved = shifted(object, disparity - std::floor(disparity));
  moved(where).copyTo(right(at_right));
  Pair p;
  cv::cvtColor(left, p.left, cv::COLOR_GRAY2BGR);
  cv::cvtColor(right, p.right, cv::COLOR_GRAY2BGR);
  return p;
}

LeftObject object_at(int id, cv::Rect2d box) {
  LeftObject o;
  o.id = id;
  o.detection.box_in_image = box;
  o.detection.score = 0.9f;
  return o;
}

StereoPipelineOptions supplied_options(SuppliedObjects objects) {
  StereoPipelineOptions o;
  o.objects = std::move(objects);
  o.model = DistanceModel::pinhole(kFocal, kBaseline);
  o.match.method = MatchMethod::kPatches;
  return o;
}

StereoPipeline make(StereoPipelineOptions options) {
  auto made = StereoPipeline::create(std::move(options));
  if (auto* e = std::get_if<PipelineError>(&made)) ADD_FAILURE() << e->message;
  return std::move(std::get<StereoPipeline>(made));
}

// Every frame of `pairs` through the pipeline, in the order they come out.
std::vector<StereoFrame> run_all(StereoPipeline& pipeline, const std::vector<Pair>& pairs) {
  std::vector<StereoFrame> frames;
  for (const Pair& p : pairs) {
    EXPECT_FALSE(pipeline.push(p.left, p.right));
    while (auto f = pipeline.next_ready()) frames.push_back(std::move(*f));
  }
  pipeline.finish();
  while (auto f = pipeline.next_ready()) frames.push_back(std::move(*f));
  return frames;
}

TEST(StereoPipelineNames, EveryKindParsesBackFromItsName) {
  for (DisparityKind k : {DisparityKind::kSubpixel, DisparityKind::kPaper})
    EXPECT_EQ(parse_disparity_kind(disparity_kind_name(k)), k);
  for (MatchMethod m : {MatchMethod::kWholeBox, MatchMethod::kPatches})
    EXPECT_EQ(parse_match_method(match_method_name(m)), m);
  EXPECT_FALSE(parse_disparity_kind("Subpixel"));
  EXPECT_FALSE(parse_match_method("ncc"));
}

TEST(StereoPipelineOptions, OutOfRangeOrContradictoryOptionsAreRefusedOnce) {
  EXPECT_FALSE(supplied_options({}).validate());
  auto refused = [](StereoPipelineOptions o, PipelineStatus status) {
    const auto error = o.validate();
    ASSERT_TRUE(error);
    EXPECT_EQ(error->status, status);
    EXPECT_FALSE(error->message.empty());
    EXPECT_TRUE(std::holds_alternative<PipelineError>(StereoPipeline::create(o)));
  };
  StereoPipelineOptions o = supplied_options({});
  o.detect_workers = 17;
  refused(o, PipelineStatus::kInvalidOptions);
  o = supplied_options({});
  o.detect_every = 0;
  refused(o, PipelineStatus::kInvalidOptions);
  o = supplied_options({});
  o.match.min_score = 1.5;
  refused(o, PipelineStatus::kInvalidOptions);
  o = supplied_options({});
  o.tracker = "sort";
  refused(o, PipelineStatus::kInvalidOptions);
  o = supplied_options({});
  o.model.reset();  // pinhole from a calibration, but there is none
  refused(o, PipelineStatus::kInvalidOptions);
  o = supplied_options({});
  o.objects = DetectorObjects{};  // no model file
  refused(o, PipelineStatus::kInvalidOptions);
  o = supplied_options({});
  o.calibration.emplace();  // no extrinsics
  refused(o, PipelineStatus::kBadInput);
}

TEST(StereoPipeline, SuppliedBoxesAreMeasuredWithTheirIdsAtFocalTimesBaselineOverDisparity) {
  const cv::Rect where(120, 80, 80, 70);
  SuppliedObjects supplied;
  for (int f = 1; f <= 3; ++f) supplied.by_frame[f] = {object_at(7, where)};
  StereoPipeline pipeline = make(supplied_options(supplied));
  const std::vector<Pair> pairs(3, object_pair(where, 12.4));
  const std::vector<StereoFrame> frames = run_all(pipeline, pairs);
  ASSERT_EQ(frames.size(), 3u);
  for (size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(frames[i].frame, long(i + 1));
    ASSERT_EQ(frames[i].objects.size(), 1u);
    const StereoObject& obj = frames[i].objects[0];
    EXPECT_EQ(obj.id, 7);
    ASSERT_TRUE(obj.match.matched) << obj.match.reason;
    EXPECT_EQ(obj.match.matched_by, "patches");
    EXPECT_NEAR(obj.match.disparity_px, 12.4, 0.15);
    ASSERT_TRUE(obj.estimate);
    EXPECT_DOUBLE_EQ(obj.estimate->distance_mm, kFocal * kBaseline / obj.match.disparity_px);
    EXPECT_DOUBLE_EQ(obj.estimate->width_mm, 80 * obj.estimate->distance_mm / kFocal);
    EXPECT_FALSE(obj.smoothed);  // smoothing is off
  }
  EXPECT_EQ(pipeline.frames_measured(), 3);
  EXPECT_FALSE(pipeline.next_ready());
}

TEST(StereoPipeline, ThePaperDisparityFeedsTheModelWhenAskedFor) {
  const cv::Rect where(120, 80, 80, 70);
  SuppliedObjects supplied;
  supplied.by_frame[1] = {object_at(1, where)};
  StereoPipelineOptions o = supplied_options(supplied);
  o.match.method = MatchMethod::kWholeBox;
  o.disparity = DisparityKind::kPaper;
  StereoPipeline pipeline = make(o);
  const std::vector<StereoFrame> frames = run_all(pipeline, {object_pair(where, 12.4)});
  ASSERT_EQ(frames.size(), 1u);
  const StereoObject& obj = frames[0].objects.at(0);
  ASSERT_TRUE(obj.match.matched && obj.estimate) << obj.match.reason;
  EXPECT_EQ(obj.match.disparity_paper_px, 12);
  EXPECT_DOUBLE_EQ(obj.estimate->distance_mm, kFocal * kBaseline / 12);
}

TEST(StereoPipeline, ObjectsWithoutIdsGetTheTrackersOrTheirIndex) {
  const cv::Rect where(120, 80, 80, 70);
  SuppliedObjects supplied;
  for (int f = 1; f <= 4; ++f)
    supplied.by_frame[f] = {object_at(-1, where), object_at(-1, cv::Rect(20, 150, 60, 60))};
  const std::vector<Pair> pairs(4, object_pair(where, 9.0));
  StereoPipelineOptions untracked = supplied_options(supplied);
  untracked.tracker = "none";
  StereoPipeline by_index = make(untracked);
  for (const StereoFrame& f : run_all(by_index, pairs)) {
    ASSERT_EQ(f.objects.size(), 2u);
    EXPECT_EQ(f.objects[0].id, 1);
    EXPECT_EQ(f.objects[1].id, 2);
  }
  StereoPipeline tracked = make(supplied_options(supplied));
  const std::vector<StereoFrame> frames = run_all(tracked, pairs);
  ASSERT_EQ(frames.size(), 4u);
  std::set<int> ids;
  for (const StereoFrame& f : frames)
    for (const StereoObject& obj : f.objects) {
      EXPECT_GE(obj.id, 1);
      ids.insert(obj.id);
    }
  EXPECT_EQ(ids.size(), 2u);  // the same two tracks throughout
  EXPECT_EQ(frames.back().objects.size(), 2u);
}

TEST(StereoPipeline, SmoothingReportsTheMedianOfTheIdsLastFrames) {
  const cv::Rect where(120, 80, 80, 70);
  const std::vector<double> disparities{10, 14, 11, 13, 9};
  SuppliedObjects supplied;
  std::vector<Pair> pairs;
  for (size_t f = 0; f < disparities.size(); ++f) {
    supplied.by_frame[int(f + 1)] = {object_at(3, where)};
    pairs.push_back(object_pair(where, disparities[f], 5));
  }
  StereoPipelineOptions o = supplied_options(supplied);
  o.smooth_window = 3;
  StereoPipeline pipeline = make(o);
  const std::vector<StereoFrame> frames = run_all(pipeline, pairs);
  ASSERT_EQ(frames.size(), disparities.size());
  std::vector<double> distances;
  for (const StereoFrame& f : frames) {
    const StereoObject& obj = f.objects.at(0);
    ASSERT_TRUE(obj.estimate && obj.smoothed) << obj.match.reason;
    EXPECT_NEAR(obj.match.disparity_px, disparities[size_t(f.frame - 1)], 0.15);
    distances.push_back(obj.estimate->distance_mm);
    std::vector<double> last(distances.end() - std::min<long>(3, long(distances.size())),
                             distances.end());
    std::sort(last.begin(), last.end());
    const double median =
        last.size() % 2 ? last[last.size() / 2] : 0.5 * (last[0] + last[1]);  // 1, 2 or 3 values
    EXPECT_DOUBLE_EQ(obj.smoothed->distance_mm, median) << "frame " << f.frame;
  }
}

TEST(StereoPipeline, AnObjectThatDoesNotMatchKeepsItsReasonAndHasNoEstimate) {
  const cv::Rect where(120, 80, 60, 50);
  SuppliedObjects supplied;
  supplied.by_frame[1] = {object_at(1, where)};
  StereoPipeline pipeline = make(supplied_options(supplied));
  Pair p = object_pair(where, 10);
  p.left(where).setTo(cv::Scalar::all(128));  // a plain object: nothing to correlate
  p.right(where - cv::Point(10, 0)).setTo(cv::Scalar::all(128));
  const std::vector<StereoFrame> frames = run_all(pipeline, {p});
  ASSERT_EQ(frames.size(), 1u);
  const StereoObject& obj = frames[0].objects.at(0);
  EXPECT_FALSE(obj.match.matched);
  EXPECT_FALSE(obj.match.reason.empty());
  EXPECT_FALSE(obj.estimate);
}

StereoCalibration calibration_of(const synth::StereoRigSpec& rig) {
  StereoCalibration c;
  c.image_size = {rig.left.width, rig.left.height};
  c.left_camera_matrix = cv::Mat(rig.left.intrinsics()).clone();
  c.right_camera_matrix = cv::Mat(rig.right().intrinsics()).clone();
  c.left_distortion = cv::Mat(rig.left.distortion).reshape(1, 1).clone();
  c.right_distortion = cv::Mat(rig.right().distortion).reshape(1, 1).clone();
  c.rotation_right_from_left = cv::Mat(rig.rotation_right_from_left()).clone();
  c.translation_right_from_left = cv::Mat(rig.translation_right_from_left()).clone();
  return c;
}

TEST(StereoPipeline, ARenderedRigIsRectifiedAndMeasuredWithItsCalibration) {
  const double height = 900;
  synth::StereoRigSpec rig = synth::downward_rig(height, {0, 0}, 550, 640, 480, 75);
  rig.right_rotation_rad = {0.002, 0.006, 0.003};
  synth::SceneSpec spec;
  synth::FlatObject card;
  card.kind = "rectangle";
  card.outline_in_world = {{-70, -45}, {70, -45}, {70, 45}, {-70, 45}};
  spec.flat_objects.push_back(card);
  const synth::RenderedStereo views = synth::render_stereo(spec, rig);
  StereoPipelineOptions o = supplied_options({});
  o.calibration = calibration_of(rig);
  o.model.reset();  // pinhole from the calibration
  o.match.method = MatchMethod::kWholeBox;
  o.match.margin_fraction = 0.15;  // an untextured card: its outline carries the match
  // The left box in rectified coordinates: the card's corners through the rectification that
  // the pipeline computes from the same calibration.
  StereoCalibration rectified = *o.calibration;
  compute_rectification(rectified);
  std::vector<cv::Point2f> corners, in_rectified;
  for (const auto& c : card.outline_in_world) {
    const auto q = rig.left.project({c.x, c.y, card.thickness_mm});
    corners.emplace_back(float(q->x), float(q->y));
  }
  cv::undistortPoints(corners, in_rectified, rectified.left_camera_matrix,
                      rectified.left_distortion, rectified.left_rectification,
                      rectified.left_projection);
  SuppliedObjects supplied;
  supplied.by_frame[1] = {object_at(1, cv::boundingRect(in_rectified))};
  o.objects = supplied;
  StereoPipeline pipeline = make(o);
  const std::vector<StereoFrame> frames = run_all(pipeline, {{views.left, views.right}});
  ASSERT_EQ(frames.size(), 1u);
  const StereoObject& obj = frames[0].objects.at(0);
  ASSERT_TRUE(obj.match.matched && obj.estimate) << obj.match.reason;
  const double truth = height - card.thickness_mm;
  EXPECT_NEAR(obj.estimate->distance_mm, truth, 0.01 * truth);
  EXPECT_NEAR(obj.estimate->width_mm, 140, 0.03 * 140);
}

TEST(StereoPipeline, ACalibrationForAnotherFrameSizeIsRefusedAtTheFirstFrame) {
  synth::StereoRigSpec rig = synth::downward_rig(900, {0, 0}, 550, 640, 480, 75);
  StereoPipelineOptions o = supplied_options({});
  o.calibration = calibration_of(rig);
  StereoPipeline pipeline = make(o);
  const Pair p = object_pair(cv::Rect(120, 80, 80, 70), 10);  // 320 x 240
  const auto error = pipeline.push(p.left, p.right);
  ASSERT_TRUE(error);
  EXPECT_EQ(error->status, PipelineStatus::kBadInput);
  EXPECT_NE(error->message.find("640x480"), std::string::npos) << error->message;
  pipeline.finish();
  EXPECT_FALSE(pipeline.next_ready());
}

// With two detectors in flight and detection every 2nd frame, a frame is measured once 4 later
// frames were pushed; the frames in between carry the last detection frame's tracks.
TEST(StereoPipeline, DetectorsWorkAheadAndFramesComeOutInOrder) {
  const std::filesystem::path shared(CAMRULER_SHARED_DIR);
  const auto model = shared / "models" / "yolov8n-coco-opset12.onnx";
  const cv::Mat photo = cv::imread((shared / "data" / "bus.jpg").string());
  if (!std::filesystem::exists(model) || photo.empty())
    GTEST_SKIP() << "needs ../shared/models/yolov8n-coco-opset12.onnx and ../shared/data/bus.jpg";
  Pair p;
  cv::resize(photo, p.left, {320, 400}, 0, 0, cv::INTER_AREA);
  cv::warpAffine(p.left, p.right, cv::Matx23d(1, 0, -10, 0, 1, 0), p.left.size());
  StereoPipelineOptions o = supplied_options({});
  DetectorObjects detector;
  detector.model_path = model.string();
  detector.input_size = 320;
  o.objects = detector;
  o.detect_workers = 2;
  o.detect_every = 2;
  StereoPipeline pipeline = make(o);
  std::vector<StereoFrame> frames;
  for (int i = 0; i < 6; ++i) {
    ASSERT_FALSE(pipeline.push(p.left, p.right));
    while (auto f = pipeline.next_ready()) frames.push_back(std::move(*f));
    EXPECT_EQ(frames.size(), size_t(std::max(0, i + 1 - 3))) << "after frame " << i + 1;
  }
  pipeline.finish();
  while (auto f = pipeline.next_ready()) frames.push_back(std::move(*f));
  ASSERT_EQ(frames.size(), 6u);
  for (size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(frames[i].frame, long(i + 1));
  ASSERT_FALSE(frames[0].objects.empty());                        // the bus and the people
  EXPECT_EQ(frames[1].objects.size(), frames[0].objects.size());  // carried, not detected
  for (const StereoObject& obj : frames[0].objects) EXPECT_FALSE(obj.detection.class_name.empty());
}

}  // namespace
}  // namespace camruler::stereo
