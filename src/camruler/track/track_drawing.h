// Tracks drawn on a video frame for `camruler track --annotated`: each track's box and "#ID class"
// label in a colour that stays the same for the track's whole life.
#pragma once

#include "camruler/track/tracker.h"

#include <opencv2/core.hpp>

#include <vector>

namespace camruler::track {

// A colour for a track ID: fixed per ID, and neighbouring IDs far apart.
cv::Scalar track_color(int track_id);

void draw_tracks(cv::Mat& frame, const std::vector<TrackedObject>& objects);

}  // namespace camruler::track
