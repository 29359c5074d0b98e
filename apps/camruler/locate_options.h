// The command lines of `camruler locate` and `camruler eval locate`: what each takes, and the
// options both share (Algorithm 2's candidate count and the correction anchor), added with the
// same words so that the two commands describe them alike.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>

namespace camruler::app {

struct LocateArgs {
  std::string image, plane_file, background, board, calib, model, seg_model, json, annotate;
  double square_mm = 0;
  float conf = 0.25f;
  int k = 0;
  std::string anchor = "half";
  bool no_cuboid = false, keep_shadows = false;
};

struct EvalLocateArgs {
  int images = 20;
  uint64_t seed = 1;
  std::string size = "1600x1200";
  double f_px = 1500;
  double tilt_min = 15, tilt_max = 40;
  double height_min = 10, height_max = 60;
  int boxes_max = 3;
  bool no_intrinsics = false, shadows = false, keep_shadows = false, quiet = false;
  int k = 0;
  std::string anchor = "half", height = "edges", finder = "sb", dump;
  bool background = false;       // locate against the empty photo (background_difference)
  bool beside = false;           // boxes on the table beside the board (implies background)
  bool light_change = false;     // the empty photo under other light (exposure, colour, gradient)
  std::string dataset;           // plane_dev-format folder: NNNN.jpg, NNNN_empty.jpg, NNNN.json
  bool no_background = false;    // with --dataset: the board finder instead of the empty photo
  bool true_intrinsics = false;  // with --dataset: the renderer's K instead of the board's estimate
};

void add_locate_options(CLI::App& sub, LocateArgs& args);
void add_eval_locate_options(CLI::App& sub, EvalLocateArgs& args);

}  // namespace camruler::app
