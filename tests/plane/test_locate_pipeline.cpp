#include "calibrated_scene.h"
#include "camruler/plane/locate_pipeline.h"

#include <gtest/gtest.h>

namespace camruler::plane {
namespace {

// A detector that reports one fixed box and counts its calls.
class FixedDetector final : public detect::Detector {
 public:
  explicit FixedDetector(cv::Rect2d box) : box_(box) {}
  std::vector<detect::Detection> detect(const cv::Mat&) override {
    ++calls;
    detect::Detection d;
    d.box_in_image = box_;
    d.class_name = "object";
    d.score = 0.9f;
    return {d};
  }
  const std::vector<std::string>& class_names() const override { return names_; }
  int calls = 0;

 private:
  cv::Rect2d box_;
  std::vector<std::string> names_{"object"};
};

void expect_same_objects(const LocateReport& a, const LocateReport& b) {
  ASSERT_EQ(a.reason, b.reason);
  EXPECT_EQ(a.object_finder, b.object_finder);
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_EQ(a.objects[i].naive_center_mm, b.objects[i].naive_center_mm);
    EXPECT_EQ(a.objects[i].corrected_center_mm, b.objects[i].corrected_center_mm);
  }
}

TEST(LocateOptionsProblem, CandidateCountOutsideItsRangeIsNamed) {
  LocateOptions o;
  EXPECT_EQ(locate_options_problem(o), "");
  o.k = kMaxCandidateCount;
  EXPECT_EQ(locate_options_problem(o), "");
  o.k = -1;
  EXPECT_NE(locate_options_problem(o).find("candidate count k"), std::string::npos);
  o.k = kMaxCandidateCount + 1;
  EXPECT_NE(locate_options_problem(o), "");
}

TEST(CorrectionAnchorName, ParsesWhatItNames) {
  for (CorrectionAnchor a : {CorrectionAnchor::kTopFace, CorrectionAnchor::kSilhouetteHalf})
    EXPECT_EQ(parse_correction_anchor(correction_anchor_name(a)), a);
  EXPECT_FALSE(parse_correction_anchor("middle"));
  EXPECT_FALSE(parse_correction_anchor(""));
}

TEST(ObjectSourceProblem, MissingModelOrPhotoIsSaidNotCrashed) {
  const cv::Mat bgr(240, 320, CV_8UC3, cv::Scalar::all(128));
  PlaneCalibration cal;
  cal.image_size = bgr.size();
  for (const ObjectSource& source :
       {ObjectSource(BackgroundSource{}), ObjectSource(DetectorSource{}),
        ObjectSource(SegmentationSource{})}) {
    EXPECT_NE(object_source_problem(source), "");
    const LocateReport report = locate_photo(cal, bgr, source, {});
    EXPECT_FALSE(report.ok());
    EXPECT_EQ(report.reason, object_source_problem(source));
  }
  EXPECT_EQ(object_source_problem(BoardDifferenceSource{}), "");
}

TEST(LocatePhoto, EachSourceGivesWhatItsFinderGives) {
  const Calibrated c = make(3, true);
  const LocateOptions options;
  expect_same_objects(locate_photo(c.cal, c.scene.bgr, BoardDifferenceSource{}, options),
                      locate_objects(c.cal, c.scene.bgr, options));
  const LocateReport against =
      locate_photo(c.cal, c.scene.bgr, BackgroundSource{c.empty.bgr}, options);
  expect_same_objects(against,
                      locate_objects_against_background(c.cal, c.scene.bgr, c.empty.bgr, options));
  EXPECT_EQ(against.object_finder, "background-difference");
  EXPECT_EQ(against.objects.size(), c.scene.boxes.size());
}

TEST(LocatePhoto, DetectorSourceRunsTheDetectorOnceUnderItsMutex) {
  const Calibrated c = make(5, true);
  ASSERT_FALSE(c.scene.boxes.empty());
  const cv::Point2d at = c.scene.boxes[0].center_in_image;
  FixedDetector detector(cv::Rect2d(at.x - 60, at.y - 60, 120, 120));
  std::mutex mutex;
  const LocateReport report =
      locate_photo(c.cal, c.scene.bgr, DetectorSource{&detector, &mutex}, {});
  EXPECT_EQ(detector.calls, 1);
  EXPECT_EQ(report.object_finder, "detector");
  EXPECT_TRUE(mutex.try_lock());  // released after the call
  mutex.unlock();
}

}  // namespace
}  // namespace camruler::plane
