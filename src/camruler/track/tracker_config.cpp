#include "camruler/track/tracker_config.h"

#include "camruler/core/enum_names.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace camruler::track {

TrackerConfig TrackerConfig::bytetrack() {
  TrackerConfig c;
  c.tracker_type = TrackerType::kByteTrack;
  c.gmc_method = GmcMethod::kNone;  // not part of bytetrack.yaml; ByteTrack has no compensation
  return c;
}

TrackerConfig TrackerConfig::botsort() {
  return TrackerConfig{};
}

const char* tracker_type_name(TrackerType type) {
  return type == TrackerType::kByteTrack ? "bytetrack" : "botsort";
}

std::optional<TrackerType> parse_tracker_type(std::string_view name) {
  constexpr TrackerType kAll[] = {TrackerType::kByteTrack, TrackerType::kBotSort};
  return parse_by_name(name, kAll, tracker_type_name);
}

std::string TrackerConfig::validate() const {
  auto unit = [](double v) { return std::isfinite(v) && v >= 0 && v <= 1; };
  if (!unit(track_high_thresh)) return "track_high_thresh must be in [0, 1].";
  if (!unit(track_low_thresh)) return "track_low_thresh must be in [0, 1].";
  if (track_low_thresh > track_high_thresh)
    return "track_low_thresh must not exceed track_high_thresh.";
  if (!unit(new_track_thresh)) return "new_track_thresh must be in [0, 1].";
  if (!unit(match_thresh)) return "match_thresh must be in [0, 1].";
  if (!unit(proximity_thresh)) return "proximity_thresh must be in [0, 1].";
  if (!unit(appearance_thresh)) return "appearance_thresh must be in [0, 1].";
  if (track_buffer < 0) return "track_buffer must be a non-negative number of frames.";
  if (!std::isfinite(frame_rate) || frame_rate <= 0) return "frame_rate must be positive.";
  return {};
}

std::optional<TrackerConfig> builtin_tracker_config(const std::string& name) {
  std::string n = name;
  std::transform(n.begin(), n.end(), n.begin(), [](unsigned char ch) { return std::tolower(ch); });
  if (n == "bytetrack" || n == "bytetrack.yaml") return TrackerConfig::bytetrack();
  if (n == "botsort" || n == "botsort.yaml" || n == "bot-sort") return TrackerConfig::botsort();
  return std::nullopt;
}

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char ch) { return std::tolower(ch); });
  return s;
}

struct Entry {
  int line;
  std::string key, value;
};

int line_of(const YAML::Node& node) {
  return node.Mark().line + 1;
}

// The text of a 1-based line of the file, without its comment and surrounding spaces: what the
// user wrote where the file stops being a list of 'key: value' lines.
std::string line_text(const std::string& text, int line) {
  std::istringstream in(text);
  std::string raw;
  int at = 0;
  while (at < line && std::getline(in, raw)) ++at;
  const size_t hash = raw.find(" #");
  if (hash != std::string::npos) raw.resize(hash);
  const size_t b = raw.find_first_not_of(" \t\r");
  const size_t e = raw.find_last_not_of(" \t\r");
  return b == std::string::npos ? std::string() : raw.substr(b, e - b + 1);
}

}  // namespace

TrackerConfigParse parse_tracker_config(const std::string& text) {
  TrackerConfigParse out;
  auto fail = [&](int line, const std::string& what) {
    out.config.reset();
    out.error = "line " + std::to_string(line) + ": " + what;
    return out;
  };
  // yaml-cpp reads the file (comments, quoting, anchors, flow style, a byte-order mark); a tracker
  // file is then one mapping of names to single values.
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return fail(e.mark.line + 1, e.msg + ".");
  }
  std::vector<Entry> entries;
  if (root.IsDefined() && !root.IsNull() && !root.IsMap())
    return fail(line_of(root),
                "expected 'key: value', got '" + line_text(text, line_of(root)) + "'.");
  if (root.IsMap()) {
    for (const auto& item : root) {
      const int line = line_of(item.first);
      if (item.first.IsNull() || (item.first.IsScalar() && item.first.Scalar().empty()))
        return fail(line, "a key is missing before ':'.");
      if (!item.first.IsScalar()) return fail(line, "a key must be a name.");
      const std::string key = item.first.Scalar();
      if (item.second.IsMap() || item.second.IsSequence())
        return fail(line, "nested keys and lists are not part of a tracker file ('" + key + "').");
      entries.push_back({line, key, item.second.IsScalar() ? item.second.Scalar() : ""});
    }
  }
  // tracker_type first: it chooses the defaults of the keys the file leaves out.
  TrackerConfig config = TrackerConfig::botsort();
  bool gmc_given = false;
  for (const Entry& e : entries) {
    if (e.key == "tracker_type") {
      const std::string v = lower(e.value);
      if (v == "bytetrack") {
        config = TrackerConfig::bytetrack();
      } else if (v == "botsort") {
        config = TrackerConfig::botsort();
      } else {
        return fail(e.line, "tracker_type must be botsort or bytetrack, got '" + e.value + "'.");
      }
    }
    if (e.key == "gmc_method") gmc_given = true;
  }
  std::vector<std::string> seen;
  for (const Entry& e : entries) {
    if (std::find(seen.begin(), seen.end(), e.key) != seen.end())
      return fail(e.line, "key '" + e.key + "' appears twice.");
    seen.push_back(e.key);
    auto number = [&](double& target) -> bool {
      const char* begin = e.value.c_str();
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(begin, &end);
      if (e.value.empty() || end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(v))
        return false;
      target = v;
      return true;
    };
    if (e.key == "tracker_type") continue;
    if (e.key == "track_high_thresh" || e.key == "track_low_thresh" ||
        e.key == "new_track_thresh" || e.key == "match_thresh" || e.key == "proximity_thresh" ||
        e.key == "appearance_thresh") {
      double v = 0;
      if (!number(v)) return fail(e.line, e.key + " must be a number, got '" + e.value + "'.");
      if (e.key == "track_high_thresh") config.track_high_thresh = v;
      if (e.key == "track_low_thresh") config.track_low_thresh = v;
      if (e.key == "new_track_thresh") config.new_track_thresh = v;
      if (e.key == "match_thresh") config.match_thresh = v;
      if (e.key == "proximity_thresh") config.proximity_thresh = v;
      if (e.key == "appearance_thresh") config.appearance_thresh = v;
    } else if (e.key == "track_buffer") {
      double v = 0;
      if (!number(v) || v != std::floor(v) || v < 0 || v > 1e6)
        return fail(e.line, "track_buffer must be a non-negative integer, got '" + e.value + "'.");
      config.track_buffer = int(v);
    } else if (e.key == "fuse_score" || e.key == "with_reid") {
      const std::string v = lower(e.value);
      bool b = false;
      if (v == "true" || v == "yes" || v == "on" || v == "1") {
        b = true;
      } else if (v == "false" || v == "no" || v == "off" || v == "0") {
        b = false;
      } else {
        return fail(e.line, e.key + " must be True or False, got '" + e.value + "'.");
      }
      if (e.key == "fuse_score") config.fuse_score = b;
      if (e.key == "with_reid") {
        config.with_reid = b;
        if (b)
          out.warnings.push_back("line " + std::to_string(e.line) +
                                 ": with_reid: True is not supported yet; tracking without "
                                 "appearance re-identification.");
      }
    } else if (e.key == "gmc_method") {
      const std::string v = lower(e.value);
      if (v == "none" || v == "null" || v == "~" || v.empty()) {
        config.gmc_method = GmcMethod::kNone;
      } else if (v == "sparseoptflow") {
        config.gmc_method = GmcMethod::kSparseOptFlow;
      } else if (v == "orb" || v == "sift" || v == "ecc") {
        config.gmc_method = GmcMethod::kSparseOptFlow;
        out.warnings.push_back("line " + std::to_string(e.line) + ": gmc_method " + e.value +
                               " is not implemented; using sparseOptFlow.");
      } else {
        return fail(e.line, "gmc_method must be sparseOptFlow, orb, sift, ecc or None, got '" +
                                e.value + "'.");
      }
    } else if (e.key == "model") {
      config.model = e.value;
    } else {
      out.warnings.push_back("line " + std::to_string(e.line) + ": unknown key '" + e.key +
                             "' ignored.");
    }
  }
  if (config.tracker_type == TrackerType::kByteTrack && gmc_given &&
      config.gmc_method != GmcMethod::kNone) {
    out.warnings.push_back("gmc_method is only used by botsort; ignored for bytetrack.");
  }
  if (const std::string why = config.validate(); !why.empty()) {
    out.error = why;
    return out;
  }
  out.config = config;
  return out;
}

}  // namespace camruler::track
