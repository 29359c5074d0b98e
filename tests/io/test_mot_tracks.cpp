// MOT records to and from what the trackers and the MOT metrics use (io/mot_tracks.h), and the
// --tracker argument's file reader (io/tracker_file.h).
#include "camruler/io/mot_tracks.h"
#include "camruler/io/tracker_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace camruler::io {
namespace {

MotRecord record(int frame, int id, double score) {
  MotRecord r;
  r.frame = frame;
  r.id = id;
  r.box_in_image = cv::Rect2d(frame, id, 10, 20);
  r.score = score;
  return r;
}

TEST(MotTracks, DetectionsAreGroupedByFrame) {
  const auto by_frame =
      detections_by_frame({record(3, -1, 0.5), record(1, -1, 0.9), record(3, -1, 0.25)});
  ASSERT_EQ(by_frame.size(), 2u);
  ASSERT_EQ(by_frame.at(3).size(), 2u);
  EXPECT_EQ(by_frame.at(3)[1].box_in_image, cv::Rect2d(3, -1, 10, 20));
  EXPECT_FLOAT_EQ(by_frame.at(3)[1].score, 0.25f);
  EXPECT_EQ(by_frame.at(1)[0].class_name, "object");
  EXPECT_EQ(by_frame.rbegin()->first, 3);
}

TEST(MotTracks, TrackerOutputBecomesRecordsOfItsFrame) {
  track::TrackedObject o;
  o.track_id = 4;
  o.box_in_image = cv::Rect2d(1, 2, 3, 4);
  o.score = 0.75f;
  const auto records = tracked_records(9, {o});
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].frame, 9);
  EXPECT_EQ(records[0].id, 4);
  EXPECT_EQ(records[0].box_in_image, o.box_in_image);
  EXPECT_DOUBLE_EQ(records[0].score, 0.75);
}

TEST(MotTracks, IgnoredGroundTruthIsDroppedOnlyWhenAsked) {
  const std::vector<MotRecord> gt = {record(1, 1, 1), record(1, 2, 0)};
  EXPECT_EQ(mot_boxes(gt, true).size(), 1u);
  ASSERT_EQ(mot_boxes(gt, false).size(), 2u);
  EXPECT_EQ(mot_boxes(gt, false)[1].id, 2);
  const auto back = mot_records(mot_boxes(gt, false), 1);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].id, 2);
  EXPECT_DOUBLE_EQ(back[1].score, 1);
}

TEST(MotTracks, GeneratedDetectionsAreNumberedFromFrameOne) {
  const auto records = detection_records({{}, {{cv::Rect2d(5, 6, 7, 8), 0.5f, 3}}});
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].frame, 2);
  EXPECT_EQ(records[0].id, -1);
  EXPECT_DOUBLE_EQ(records[0].score, 0.5);
}

std::string written(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("camruler-tracker-" + name);
  std::ofstream(path) << text;
  return path.string();
}

TEST(TrackerFile, BuiltInNamesFilesAndWhatIsNeither) {
  ASSERT_TRUE(load_tracker_file("bytetrack").config);
  EXPECT_EQ(load_tracker_file("botsort.yaml").config->tracker_type, track::TrackerType::kBotSort);

  const std::string file = written("ok.yaml", "tracker_type: bytetrack\ntrack_buffer: 60\n");
  const TrackerFileLoad loaded = load_tracker_file(file);
  ASSERT_TRUE(loaded.config) << loaded.error;
  EXPECT_EQ(loaded.config->tracker_type, track::TrackerType::kByteTrack);

  const TrackerFileLoad missing = load_tracker_file("/nonexistent/tracker.yaml");
  EXPECT_FALSE(missing.config);
  EXPECT_TRUE(missing.not_a_file);
  EXPECT_NE(missing.error.find("is neither"), std::string::npos);

  const TrackerFileLoad folder = load_tracker_file(std::filesystem::temp_directory_path());
  EXPECT_FALSE(folder.config);
  EXPECT_FALSE(folder.not_a_file);  // it exists: an input error, not a usage error

  const TrackerFileLoad bad = load_tracker_file(written("bad.yaml", "track_buffer: [x\n"));
  EXPECT_FALSE(bad.config);
  EXPECT_NE(bad.error.find("camruler-tracker-bad.yaml: "), std::string::npos) << bad.error;
}

TEST(TrackerFile, AFileFarLargerThanATrackerFileIsRefusedUnread) {
  const TrackerFileLoad big =
      load_tracker_file(written("big.yaml", std::string(kMaxTrackerFileBytes + 10, '#')));
  EXPECT_FALSE(big.config);
  EXPECT_NE(big.error.find("over 1 MB"), std::string::npos) << big.error;
}

}  // namespace
}  // namespace camruler::io
