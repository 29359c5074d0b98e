// The command line of `camruler track`: what it takes and the words that describe each option.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

namespace camruler::app {

struct TrackArgs {
  std::string video_positional, video;
  std::string model;
  std::string detections;
  std::string tracker = "botsort";
  std::string output = "-";
  std::string annotated;
  double fps = 0;
  float conf = 0.1f;  // detector threshold: low enough to feed ByteTrack's second association
  int imgsz = 0;
};

void add_track_options(CLI::App& sub, TrackArgs& args);

}  // namespace camruler::app
