// `camruler eval stereo`: accuracy of the stereo matcher on real and generated data.
//
//   --kitti DIR       KITTI object frames (image_2, image_3, calib, label_2): the labels' left 2D
//                     boxes are the detections, scored against each labelled 3D box's visible
//                     surface (eval/stereo_kitti_score.h). The boxes of a frame are matched
//                     together, with occlusion between them (stereo/box_occlusion.h;
//                     --no-occlusion matches each on its own).
//   --middlebury DIR  Middlebury 2014 scenes: disparity accuracy of the NCC matcher at a grid of
//                     sample points (eval/stereo_middlebury_score.h).
//   --renders DIR     rendered pairs with synth-gt/1 truth (stereo_render_eval.h).
//   --synthetic       the paper's tables on generated scenes (eval/stereo_synthetic_text.h).
//   --shared DIR      KITTI, Middlebury and renders from DIR/data/{kitti,middlebury,stereo}_dev.
#include "command.h"
#include "exit_codes.h"
#include "stereo_common.h"
#include "stereo_render_eval.h"

#include "camruler/eval/stereo_kitti_score.h"
#include "camruler/eval/stereo_middlebury_score.h"
#include "camruler/eval/stereo_synthetic_text.h"
#include "camruler/io/kitti_object.h"
#include "camruler/io/pfm_image.h"
#include "camruler/media/image_decoding.h"
#include "camruler/stereo/box_occlusion.h"
#include "camruler/stereo/object_extent.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <filesystem>
#include <iostream>

namespace camruler::app {
namespace {

namespace fs = std::filesystem;

int fail(int code, const std::string& message) {
  return std::cerr << "camruler eval stereo: " << message << "\n", code;
}

struct Options {
  std::string kitti, middlebury, renders, shared;
  std::string method = "patches";
  bool per_object = false, no_occlusion = false, synthetic = false;
  double foreground_quantile = stereo::MatchOptions{}.foreground_quantile;
  int patch_grid = stereo::MatchOptions{}.patch_grid;
  uint64_t seed = 1;
};

// --no-occlusion: each box matched on its own.
std::vector<stereo::StereoMatch> match_each(const cv::Mat& left, const cv::Mat& right,
                                            const std::vector<cv::Rect2d>& boxes,
                                            const stereo::MatchOptions& match) {
  std::vector<stereo::StereoMatch> matches;
  for (const cv::Rect2d& b : boxes)
    matches.push_back(stereo::match_in_right(left, right, b, match));
  return matches;
}

int eval_kitti(const std::string& dir, const stereo::MatchOptions& match, bool occlusion,
               bool per_object) {
  const std::vector<std::string> frames = io::kitti_frame_ids(dir);
  if (frames.empty()) return fail(kExitInput, dir + " has no label_2/*.txt (KITTI layout)");
  std::vector<eval::KittiObjectScore> rows;
  int without_truth = 0;
  for (const std::string& id : frames) {
    std::string why;
    const auto truth = io::read_kitti_frame(dir, id, &why);
    if (!truth && !fail(0, id + ": " + why + ", skipped")) continue;
    const auto left = load_gray(io::kitti_image_path(dir, "image_2", id)),
               right = load_gray(io::kitti_image_path(dir, "image_3", id));
    if ((!left || !right) && !fail(0, id + ": images unreadable, skipped")) continue;
    std::vector<cv::Rect2d> boxes;
    for (const auto& o : truth->objects) boxes.push_back(o.box_in_left);
    const std::vector<stereo::StereoMatch> matches =
        occlusion ? stereo::match_boxes_in_right(*left, *right, boxes, match)
                  : match_each(*left, *right, boxes, match);
    const auto model = stereo::DistanceModel::pinhole(truth->focal_px(), truth->baseline_m() * 1e3);
    for (auto& row : eval::score_kitti_frame(
             *truth, matches, &without_truth,
             stereo::measure_object_extents(*left, *right, boxes, matches, model,
                                            {truth->p2(0, 2), truth->p2(1, 2)})))
      rows.push_back(std::move(row));
  }
  std::cout << "KITTI (" << dir << "): " << frames.size() << " frames, " << rows.size()
            << " labelled objects, left boxes from label_2, NCC method "
            << stereo::match_method_name(match.method) << ", pinhole Z = f B / d\n";
  if (without_truth > 0)
    std::cout << without_truth
              << " labelled objects left out: no ray through their 2D box reaches their 3D box\n";
  if (per_object) std::cout << eval::kitti_per_object_text(rows);
  std::cout << eval::kitti_summary_text(rows);
  return kExitOk;
}

int eval_middlebury(const std::string& dir, const stereo::MatchOptions& match) {
  std::vector<fs::path> scenes;
  for (const auto& e : fs::directory_iterator(dir))
    if (fs::exists(e.path() / "disp0GT.pfm")) scenes.push_back(e.path());
  std::sort(scenes.begin(), scenes.end());
  if (scenes.empty()) return fail(kExitInput, "no Middlebury scenes (disp0GT.pfm) in " + dir);
  std::cout << eval::middlebury_header_text(dir, match.min_score);
  for (const fs::path& scene : scenes) {
    const cv::Mat l = media::read_image((scene / "im0.png").string(), cv::IMREAD_GRAYSCALE);
    const cv::Mat r = media::read_image((scene / "im1.png").string(), cv::IMREAD_GRAYSCALE);
    const cv::Mat mask =
        media::read_image((scene / "mask0nocc.png").string(), cv::IMREAD_GRAYSCALE);
    const auto truth = io::read_pfm((scene / "disp0GT.pfm").string());
    if (l.empty() || r.empty() || !truth || truth->size() != l.size()) {
      fail(0, scene.string() + ": unreadable images or ground truth");
      continue;
    }
    std::cout << eval::middlebury_row_text(scene.filename().string(),
                                           eval::score_middlebury_scene(l, r, *truth, mask, match));
  }
  return kExitOk;
}

void add_flags(CLI::App& sub, Options& o) {
  sub.add_option("--kitti", o.kitti, "KITTI object folder (image_2 image_3 calib label_2)");
  sub.add_option("--middlebury", o.middlebury, "folder of Middlebury 2014 scenes");
  sub.add_option("--renders", o.renders, "rendered pairs with synth-gt/1 truth (NNNN.json ...)");
  sub.add_option("--shared", o.shared,
                 "shared data folder: uses data/kitti_dev, data/middlebury_dev, data/stereo_dev");
  sub.add_option("--method", o.method,
                 "NCC matching: patches (the whole box where too few match) or box (the paper's)")
      ->capture_default_str();
  sub.add_flag("--per-object", o.per_object, "print every object (KITTI, renders)");
  sub.add_option("--foreground-quantile", o.foreground_quantile,
                 "KITTI, patches: the quantile of the mode's cluster reported (0.5 median, 1 max)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  sub.add_option("--patch-grid", o.patch_grid, "KITTI, patches: N x N patches per box")
      ->capture_default_str()
      ->check(CLI::Range(2, 16));
  sub.add_flag("--no-occlusion", o.no_occlusion,
               "KITTI: match each box on its own, overlaps with nearer boxes included");
  sub.add_flag("--synthetic", o.synthetic, "the paper's tables on generated stereo scenes");
  sub.add_option("--seed", o.seed, "seed of the generated scenes")->capture_default_str();
}

int run(const Options& o) {
  std::string kitti = o.kitti, middlebury = o.middlebury, renders = o.renders;
  if (!o.shared.empty()) {
    const fs::path data = fs::path(o.shared) / "data";
    if (kitti.empty()) kitti = (data / "kitti_dev").string();
    if (middlebury.empty()) middlebury = (data / "middlebury_dev").string();
    if (renders.empty()) renders = (data / "stereo_dev").string();
  }
  if (kitti.empty() && middlebury.empty() && renders.empty() && !o.synthetic)
    return fail(kExitUsage, "give --synthetic, --kitti, --middlebury, --renders or --shared.");
  const auto method = stereo::parse_match_method(o.method);
  if (!method) return fail(kExitUsage, "--method is patches or box.");
  stereo::MatchOptions match;
  match.method = *method;
  match.band_px = 2;
  match.foreground_quantile = o.foreground_quantile;
  match.patch_grid = o.patch_grid;
  int rc = kExitOk;
  if (o.synthetic) {
    int failed = 0;
    std::cout << eval::synthetic_stereo_tables(o.seed, match.method, &failed);
    if (failed > 0) rc = kExitPartial;
    if (!kitti.empty() || !middlebury.empty()) std::cout << "\n";
  }
  if (!kitti.empty()) {
    if (!fs::exists(kitti)) return fail(kExitInput, kitti + " does not exist");
    rc = std::max(rc, eval_kitti(kitti, match, !o.no_occlusion, o.per_object));
  }
  if (!renders.empty()) {
    if (!fs::is_directory(renders)) return fail(kExitInput, renders + " is not a folder");
    if (!kitti.empty()) std::cout << "\n";
    rc = std::max(rc, eval_stereo_renders(renders, match, o.per_object));
  }
  if (!middlebury.empty()) {
    if (!fs::exists(middlebury)) return fail(kExitInput, middlebury + " does not exist");
    std::cout << "\n";
    rc = std::max(rc, eval_middlebury(middlebury, match));
  }
  return rc;
}

RunFn setup_eval_stereo(CLI::App& sub) {
  auto o = std::make_shared<Options>();
  add_flags(sub, *o);
  return [o] { return run(*o); };
}

const bool registered = register_command(
    {"eval stereo", "Stereo accuracy on KITTI, Middlebury and generated stereo scenes",
     &setup_eval_stereo});

}  // namespace
}  // namespace camruler::app
