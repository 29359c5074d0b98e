// Conversions between MOT text records (io/mot_io.h) and what the trackers and their metrics use:
// detections grouped by frame for a tracker, tracker output as records, records as the metrics'
// boxes, and a generated sequence's detections as records.
//
//   auto by_frame = detections_by_frame(std::get<0>(io::read_mot_file("det.txt")));
//   out << format_mot(tracked_records(frame_no, tracker->update(by_frame[frame_no], frame)));
#pragma once

#include "camruler/detect/detector.h"
#include "camruler/io/mot_io.h"
#include "camruler/synth/track_sequence.h"
#include "camruler/track/mot_metrics.h"
#include "camruler/track/tracker.h"

#include <map>
#include <vector>

namespace camruler::io {

// Each frame's detections (class "object", the record's score); frames without any are absent.
std::map<int, std::vector<detect::Detection>> detections_by_frame(
    const std::vector<MotRecord>& records);

// One frame's tracker output as records (the track ID, the box, the matched detection's score).
std::vector<MotRecord> tracked_records(int frame, const std::vector<track::TrackedObject>& objects);

// drop_ignored: MOT16/17 ground truth, where column 7 is the "consider" flag and 0 marks a box to
// ignore.
std::vector<track::MotBox> mot_boxes(const std::vector<MotRecord>& records, bool drop_ignored);

// Boxes as records, each with the same score.
std::vector<MotRecord> mot_records(const std::vector<track::MotBox>& boxes, double score);

// A generated sequence's detections (index 0 is frame 1) as records with ID -1.
std::vector<MotRecord> detection_records(
    const std::vector<std::vector<synth::SimulatedDetection>>& detections);

}  // namespace camruler::io
