#include "camruler/track/tracker_config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace camruler::track {
namespace {

// Ultralytics' botsort.yaml as shipped (comments and all).
constexpr const char* kUltralyticsBotsort =
    R"(# Ultralytics AGPL-3.0 License - https://ultralytics.com/license

# Default Ultralytics settings for BoT-SORT tracker when using mode="track"
tracker_type: botsort # tracker type, ['botsort', 'bytetrack']
track_high_thresh: 0.25 # threshold for the first association
track_low_thresh: 0.1 # threshold for the second association
new_track_thresh: 0.25 # threshold for init new track if the detection does not match any tracks
track_buffer: 30 # buffer to calculate the time when to remove tracks
match_thresh: 0.8 # threshold for matching tracks
fuse_score: True # Whether to fuse confidence scores with the iou distances before matching
# min_box_area: 10  # threshold for min box areas(for tracker evaluation, not used for now)

# BoT-SORT settings
gmc_method: sparseOptFlow # method of global motion compensation
# ReID model related thresh
proximity_thresh: 0.5 # minimum IoU for valid match with ReID
appearance_thresh: 0.8 # minimum appearance similarity for ReID
with_reid: False
model: auto # uses native features if detector is YOLO else yolo11n-cls.pt
)";

TEST(TrackerConfig, ReadsUltralyticsBotsortFileUnchanged) {
  const TrackerConfigParse p = parse_tracker_config(kUltralyticsBotsort);
  ASSERT_TRUE(p.config) << p.error;
  EXPECT_TRUE(p.warnings.empty()) << p.warnings.front();
  const TrackerConfig& c = *p.config;
  const TrackerConfig d = TrackerConfig::botsort();
  EXPECT_EQ(c.tracker_type, TrackerType::kBotSort);
  EXPECT_EQ(c.track_high_thresh, d.track_high_thresh);
  EXPECT_EQ(c.track_low_thresh, 0.1);
  EXPECT_EQ(c.new_track_thresh, 0.25);
  EXPECT_EQ(c.track_buffer, 30);
  EXPECT_EQ(c.match_thresh, 0.8);
  EXPECT_TRUE(c.fuse_score);
  EXPECT_EQ(c.gmc_method, GmcMethod::kSparseOptFlow);
  EXPECT_EQ(c.proximity_thresh, 0.5);
  EXPECT_EQ(c.appearance_thresh, 0.8);
  EXPECT_FALSE(c.with_reid);
  EXPECT_EQ(c.model, "auto");
}

TEST(TrackerConfig, BytetrackFileAndDefaults) {
  const TrackerConfigParse p = parse_tracker_config(
      "%YAML 1.0\n---\ntracker_type: 'bytetrack'\ntrack_buffer: 60\r\nfuse_score: false\n");
  ASSERT_TRUE(p.config) << p.error;
  EXPECT_EQ(p.config->tracker_type, TrackerType::kByteTrack);
  EXPECT_EQ(p.config->track_buffer, 60);
  EXPECT_FALSE(p.config->fuse_score);
  EXPECT_EQ(p.config->gmc_method, GmcMethod::kNone);
  EXPECT_EQ(p.config->track_high_thresh, 0.25);
  EXPECT_EQ(p.config->max_frames_lost(), 60);
  TrackerConfig at60 = *p.config;
  at60.frame_rate = 60;
  EXPECT_EQ(at60.max_frames_lost(), 120);
}

TEST(TrackerConfig, ErrorsNameTheLine) {
  EXPECT_EQ(parse_tracker_config("tracker_type: botsort\ntrack_buffer: many\n").error,
            "line 2: track_buffer must be a non-negative integer, got 'many'.");
  EXPECT_EQ(parse_tracker_config("match_thresh 0.8\n").error,
            "line 1: expected 'key: value', got 'match_thresh 0.8'.");
  EXPECT_EQ(parse_tracker_config("fuse_score: maybe\n").error,
            "line 1: fuse_score must be True or False, got 'maybe'.");
  EXPECT_EQ(parse_tracker_config("tracker_type: sort\n").error,
            "line 1: tracker_type must be botsort or bytetrack, got 'sort'.");
  EXPECT_EQ(parse_tracker_config("match_thresh: 0.8\nmatch_thresh: 0.7\n").error,
            "line 2: key 'match_thresh' appears twice.");
  EXPECT_EQ(parse_tracker_config("track_high_thresh: 1.5\n").error,
            "track_high_thresh must be in [0, 1].");
  EXPECT_EQ(parse_tracker_config("track_high_thresh: 0.2\ntrack_low_thresh: 0.3\n").error,
            "track_low_thresh must not exceed track_high_thresh.");
  EXPECT_FALSE(parse_tracker_config("a:\n  b: 1\n").config);
}

TEST(TrackerConfig, WarningsForWhatIsNotImplemented) {
  const TrackerConfigParse p =
      parse_tracker_config("with_reid: True\ngmc_method: ecc\nmin_hits: 2\n");
  ASSERT_TRUE(p.config) << p.error;
  ASSERT_EQ(p.warnings.size(), 3u);
  EXPECT_NE(p.warnings[0].find("with_reid"), std::string::npos);
  EXPECT_NE(p.warnings[1].find("sparseOptFlow"), std::string::npos);
  EXPECT_NE(p.warnings[2].find("min_hits"), std::string::npos);
  EXPECT_EQ(parse_tracker_config("gmc_method: None\n").config->gmc_method, GmcMethod::kNone);
}

TEST(TrackerConfig, Builtins) {
  EXPECT_EQ(builtin_tracker_config("ByteTrack")->tracker_type, TrackerType::kByteTrack);
  EXPECT_EQ(builtin_tracker_config("botsort.yaml")->tracker_type, TrackerType::kBotSort);
  EXPECT_FALSE(builtin_tracker_config("deepsort"));
  EXPECT_TRUE(TrackerConfig::botsort().validate().empty());
}

// What a YAML reader gives for free: quoting, comments after quotes, anchors and flow style.
TEST(TrackerConfig, ReadsYamlAsYaml) {
  const auto p = parse_tracker_config(
      "tracker_type: 'bytetrack'  # quoted\n"
      "track_high_thresh: &high 0.4\n"
      "new_track_thresh: *high\n"
      "model: \"a # not a comment\"\n");
  ASSERT_TRUE(p.config) << p.error;
  EXPECT_EQ(p.config->tracker_type, TrackerType::kByteTrack);
  EXPECT_EQ(p.config->new_track_thresh, 0.4);
  EXPECT_EQ(p.config->model, "a # not a comment");
  const auto flow = parse_tracker_config("{tracker_type: botsort, track_buffer: 45}\n");
  ASSERT_TRUE(flow.config) << flow.error;
  EXPECT_EQ(flow.config->track_buffer, 45);
  EXPECT_TRUE(parse_tracker_config("").config);  // an empty file: the defaults
}

TEST(TrackerConfig, BrokenYamlNamesTheLine) {
  const auto p = parse_tracker_config("tracker_type: botsort\nmatch_thresh: [0.8\n");
  EXPECT_FALSE(p.config);
  EXPECT_EQ(p.error.rfind("line ", 0), 0u) << p.error;
  EXPECT_EQ(parse_tracker_config("match_thresh: [0.8, 0.7]\n").error,
            "line 1: nested keys and lists are not part of a tracker file ('match_thresh').");
  EXPECT_EQ(parse_tracker_config(": 0.8\n").error, "line 1: a key is missing before ':'.");
  EXPECT_FALSE(parse_tracker_config(std::string(5000, '[')).config);  // too deep: refused
}

// Every input the tracker_config fuzzer kept or crashed on (tests/fuzz/) parses again without
// crashing or throwing.
TEST(TrackerConfig, FuzzInputsParseWithoutCrashing) {
  int inputs = 0;
  for (const char* dir : {"tests/fuzz/tracker_config", "tests/fuzz/regressions/tracker_config"}) {
    const std::filesystem::path path = std::filesystem::path(CAMRULER_SOURCE_DIR) / dir;
    if (!std::filesystem::is_directory(path)) continue;
    for (const auto& entry : std::filesystem::directory_iterator(path)) {
      std::ifstream file(entry.path(), std::ios::binary);
      const std::string text{std::istreambuf_iterator<char>(file), {}};
      const TrackerConfigParse p = parse_tracker_config(text);
      EXPECT_NE(p.config.has_value(), !p.error.empty()) << entry.path();
      ++inputs;
    }
  }
  EXPECT_GT(inputs, 0);
}

}  // namespace
}  // namespace camruler::track
