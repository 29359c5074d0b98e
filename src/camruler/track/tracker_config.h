// Tracker parameters in the form of Ultralytics' tracker files, so that a user's bytetrack.yaml
// or botsort.yaml works unchanged:
//
//   tracker_type: botsort      # botsort | bytetrack
//   track_high_thresh: 0.25    # detections at or above: first association
//   track_low_thresh: 0.1      # detections above, below track_high_thresh: second association
//   new_track_thresh: 0.25     # an unmatched detection at or above starts a track
//   track_buffer: 30           # frames a lost track is kept (scaled by frame_rate / 30)
//   match_thresh: 0.8          # largest cost (1 - IoU, score-fused) accepted in the first stage
//   fuse_score: True           # multiply IoU by the detection score before matching
//   gmc_method: sparseOptFlow  # BoT-SORT camera-motion compensation: sparseOptFlow | none
//   proximity_thresh: 0.5      # BoT-SORT ReID gate (ReID not implemented yet)
//   appearance_thresh: 0.8     # BoT-SORT ReID gate (ReID not implemented yet)
//   with_reid: False
//   model: auto
//
// Defaults are the current Ultralytics ones (ultralytics/cfg/trackers/bytetrack.yaml and
// botsort.yaml after the October 2024 change that lowered track_high_thresh from 0.5 and
// new_track_thresh from 0.6 to 0.25, and the 2025 ReID support that set appearance_thresh 0.8).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace camruler::track {

enum class TrackerType { kByteTrack, kBotSort };
// Ultralytics also offers orb, sift and ecc; they are read as sparseOptFlow with a warning.
enum class GmcMethod { kNone, kSparseOptFlow };

struct TrackerConfig {
  TrackerType tracker_type = TrackerType::kBotSort;
  double track_high_thresh = 0.25;
  double track_low_thresh = 0.1;
  double new_track_thresh = 0.25;
  int track_buffer = 30;  // frames at 30 fps
  double match_thresh = 0.8;
  bool fuse_score = true;
  GmcMethod gmc_method = GmcMethod::kSparseOptFlow;
  double proximity_thresh = 0.5;
  double appearance_thresh = 0.8;
  bool with_reid = false;  // read and kept; re-identification is not implemented
  std::string model = "auto";
  double frame_rate = 30;  // video frame rate; max_frames_lost() = int(frame_rate / 30 * buffer)

  int max_frames_lost() const { return int(frame_rate / 30.0 * track_buffer); }
  static TrackerConfig bytetrack();  // Ultralytics bytetrack.yaml
  static TrackerConfig botsort();    // Ultralytics botsort.yaml
  // Empty when valid, else one sentence naming the bad parameter.
  std::string validate() const;
};

const char* tracker_type_name(TrackerType type);
std::optional<TrackerType> parse_tracker_type(
    std::string_view name);  // the inverse of tracker_type_name

struct TrackerConfigParse {
  std::optional<TrackerConfig> config;  // nullopt: error says why
  std::string error;                    // "line 4: track_buffer must be an integer, got 'x'"
  std::vector<std::string> warnings;    // unknown keys, unsupported values that were replaced
};

// Parses the flat `key: value` text of an Ultralytics tracker file (comments after '#', blank
// lines, an optional %YAML header or '---', quoted strings, True/False/true/false). Keys that are
// absent keep the defaults of the file's tracker_type (botsort when it is absent too).
TrackerConfigParse parse_tracker_config(const std::string& text);

// "bytetrack" or "botsort" (also "bytetrack.yaml", "botsort.yaml"): the built-in defaults.
std::optional<TrackerConfig> builtin_tracker_config(const std::string& name);

}  // namespace camruler::track
