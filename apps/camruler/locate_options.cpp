#include "locate_options.h"

namespace camruler::app {
namespace {

void add_correction_options(CLI::App& sub, int& k, std::string& anchor) {
  sub.add_option(
      "--k", k,
      "Algorithm 2's candidate count (default 0: all of E_l; the paper: a neighbourhood)");
  sub.add_option("--anchor", anchor,
                 "half (silhouette centre + V_ul/2, default) or top (top face + V_ul)");
}

}  // namespace

void add_locate_options(CLI::App& sub, LocateArgs& args) {
  sub.add_option("image", args.image, "Photo of the work plane with objects on it")->required();
  sub.add_option("--plane", args.plane_file, "Plane calibration from `camruler plane calibrate`");
  sub.add_option("--background", args.background,
                 "Photo of the same cell without the objects (same camera, same place): objects "
                 "are found anywhere on the plane as what differs from it");
  sub.add_option("--board", args.board,
                 "Inner corners COLSxROWS: calibrate from this photo (board must be visible)");
  sub.add_option("--square", args.square_mm, "Square size in mm (with --board)");
  sub.add_option("--calib", args.calib,
                 "Camera intrinsics from `camruler calibrate` (with --board)");
  sub.add_option("--model", args.model,
                 "YOLO ONNX model: find objects with it instead of by board difference");
  sub.add_option("--seg-model", args.seg_model,
                 "YOLOv8-seg ONNX model with two classes (top face, sides): objects and faces "
                 "from its masks");
  sub.add_option("--conf", args.conf, "Detector confidence threshold (default 0.25)");
  sub.add_option("--json", args.json, "Write the report as JSON (schema camruler.locate/1)");
  sub.add_option("--annotate", args.annotate,
                 "Write the photo with faces, E_u, E_l, V_ul and centres drawn");
  add_correction_options(sub, args.k, args.anchor);
  sub.add_flag("--no-cuboid", args.no_cuboid, "Skip the cuboid fit");
  sub.add_flag("--keep-shadows", args.keep_shadows,
               "Count cast shadows on the board as part of the objects (no shadow model)");
}

void add_eval_locate_options(CLI::App& sub, EvalLocateArgs& args) {
  sub.add_option("--images", args.images, "Generated scenes (default 20)");
  sub.add_option("--seed", args.seed, "First seed; scene i uses seed + i (default 1)");
  sub.add_option("--size", args.size, "Image size WxH (default 1600x1200)");
  sub.add_option("--tilt-min", args.tilt_min, "Camera tilt range, degrees (default 15..40)");
  sub.add_option("--tilt-max", args.tilt_max);
  sub.add_option("--height-min", args.height_min, "Box height range, mm (default 10..60)");
  sub.add_option("--height-max", args.height_max);
  sub.add_option("--boxes", args.boxes_max, "At most this many boxes per scene (default 3)");
  sub.add_flag("--no-intrinsics", args.no_intrinsics,
               "Do not give the true intrinsics: the pose is estimated from the board alone");
  sub.add_flag("--shadows", args.shadows, "Render cast shadows (harder; see docs/WORKPLANE.md)");
  sub.add_flag("--keep-shadows", args.keep_shadows,
               "Count cast shadows as part of the objects (locate without its shadow model)");
  add_correction_options(sub, args.k, args.anchor);
  sub.add_option("--height", args.height,
                 "Height for the corrected centre: edges (fitted to E_u and E_l, default) or "
                 "shift (read from V_ul)");
  sub.add_option("--finder", args.finder, "Board finder: sb (default), classic or hough");
  sub.add_flag("--quiet", args.quiet, "Only the summary table");
  sub.add_option("--dump", args.dump, "Write each scene and its annotation into this folder");
  sub.add_flag("--background", args.background,
               "Locate against the empty photo (objects found as what differs from it)");
  sub.add_flag("--beside", args.beside,
               "Boxes on the table beside the board, located against the empty photo");
  sub.add_flag("--light-change", args.light_change,
               "The empty photo under other light (gradient, ambient, exposure, white balance)");
  sub.add_option("--dataset", args.dataset,
                 "Score a folder of cells (NNNN.jpg, NNNN_empty.jpg, NNNN.json synth-gt/1) "
                 "instead of generated scenes: each calibrated on its empty photo and located "
                 "against it");
  sub.add_flag("--no-background", args.no_background,
               "With --dataset: find objects on the board only (no empty photo)");
  sub.add_flag("--true-intrinsics", args.true_intrinsics,
               "With --dataset: give the renderer's camera matrix (else estimated from the board)");
}

}  // namespace camruler::app
