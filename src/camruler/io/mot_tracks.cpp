#include "camruler/io/mot_tracks.h"

namespace camruler::io {

std::map<int, std::vector<detect::Detection>> detections_by_frame(
    const std::vector<MotRecord>& records) {
  std::map<int, std::vector<detect::Detection>> by_frame;
  for (const MotRecord& r : records) {
    detect::Detection d;
    d.box_in_image = r.box_in_image;
    d.score = float(r.score);
    d.class_name = "object";
    by_frame[r.frame].push_back(d);
  }
  return by_frame;
}

std::vector<MotRecord> tracked_records(int frame,
                                       const std::vector<track::TrackedObject>& objects) {
  std::vector<MotRecord> records;
  records.reserve(objects.size());
  for (const track::TrackedObject& o : objects) {
    MotRecord r;
    r.frame = frame;
    r.id = o.track_id;
    r.box_in_image = o.box_in_image;
    r.score = o.score;
    records.push_back(r);
  }
  return records;
}

std::vector<track::MotBox> mot_boxes(const std::vector<MotRecord>& records, bool drop_ignored) {
  std::vector<track::MotBox> boxes;
  for (const MotRecord& r : records) {
    if (drop_ignored && r.score == 0) continue;
    boxes.push_back({r.frame, r.id, r.box_in_image});
  }
  return boxes;
}

std::vector<MotRecord> mot_records(const std::vector<track::MotBox>& boxes, double score) {
  std::vector<MotRecord> records;
  records.reserve(boxes.size());
  for (const track::MotBox& b : boxes) {
    MotRecord r;
    r.frame = b.frame;
    r.id = b.id;
    r.box_in_image = b.box_in_image;
    r.score = score;
    records.push_back(r);
  }
  return records;
}

std::vector<MotRecord> detection_records(
    const std::vector<std::vector<synth::SimulatedDetection>>& detections) {
  std::vector<MotRecord> records;
  for (std::size_t f = 0; f < detections.size(); ++f)
    for (const synth::SimulatedDetection& d : detections[f]) {
      MotRecord r;
      r.frame = int(f) + 1;
      r.box_in_image = d.box_in_image;
      r.score = d.score;
      records.push_back(r);
    }
  return records;
}

}  // namespace camruler::io
