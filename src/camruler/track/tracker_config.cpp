#include "camruler/track/tracker_config.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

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

std::string trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

// Removes a '#' comment that is not inside quotes.
std::string strip_comment(const std::string& s) {
  char quote = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    const char ch = s[i];
    if (quote) {
      if (ch == quote) quote = 0;
    } else if (ch == '"' || ch == '\'') {
      quote = ch;
    } else if (ch == '#' && (i == 0 || std::isspace(static_cast<unsigned char>(s[i - 1])))) {
      return s.substr(0, i);
    }
  }
  return s;
}

std::string unquote(const std::string& s) {
  if (s.size() >= 2 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front())
    return s.substr(1, s.size() - 2);
  return s;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char ch) { return std::tolower(ch); });
  return s;
}

struct Entry {
  int line;
  std::string key, value;
};

}  // namespace

TrackerConfigParse parse_tracker_config(const std::string& text) {
  TrackerConfigParse out;
  std::vector<Entry> entries;
  std::istringstream in(text);
  std::string raw;
  int line_no = 0;
  auto fail = [&](int line, const std::string& what) {
    out.config.reset();
    out.error = "line " + std::to_string(line) + ": " + what;
    return out;
  };
  while (std::getline(in, raw)) {
    ++line_no;
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    if (line_no == 1 && raw.size() >= 3 && raw.compare(0, 3, "\xEF\xBB\xBF") == 0)
      raw = raw.substr(3);  // UTF-8 byte-order mark
    const std::string line = trim(strip_comment(raw));
    if (line.empty() || line[0] == '%' || line == "---" || line == "...") continue;
    const size_t colon = line.find(':');
    if (colon == std::string::npos)
      return fail(line_no, "expected 'key: value', got '" + line + "'.");
    Entry e{line_no, trim(line.substr(0, colon)), unquote(trim(line.substr(colon + 1)))};
    if (e.key.empty()) return fail(line_no, "a key is missing before ':'.");
    if (!raw.empty() && std::isspace(static_cast<unsigned char>(raw[0])))
      return fail(line_no, "nested keys are not part of a tracker file ('" + e.key + "').");
    entries.push_back(std::move(e));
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
