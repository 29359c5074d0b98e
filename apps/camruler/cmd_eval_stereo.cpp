// `camruler eval stereo`: accuracy of the stereo pipeline on real and generated data.
//
//   --kitti DIR       KITTI object frames (image_2, image_3, calib, label_2): the labels' left 2D
//                     boxes are the detections; each object's true distance is the median depth
//                     of the labelled 3D box's visible surface (rays through the 2D box cast
//                     onto the 3D box, less those that hit another labelled box first;
//                     stereo/visible_surface.h), not its centre, up to half a car behind. The
//                     boxes of a frame are matched together, with occlusion between them
//                     (stereo/box_occlusion.h; --no-occlusion matches each on its own).
//   --middlebury DIR  Middlebury 2014 scenes (im0, im1, disp0GT.pfm, mask0nocc.png): disparity
//                     accuracy of the NCC matcher at a grid of sample points.
//   --shared DIR      both, from DIR/data/kitti_dev and DIR/data/middlebury_dev.
#include "command.h"
#include "exit_codes.h"
#include "stereo_common.h"
#include "stereo_render_eval.h"

#include "camruler/io/image_loader.h"
#include "camruler/stereo/box_occlusion.h"
#include "camruler/stereo/distance_model.h"
#include "camruler/stereo/kitti_difficulty.h"
#include "camruler/stereo/ncc_matcher.h"
#include "camruler/stereo/synthetic_evaluation.h"
#include "camruler/stereo/visible_surface.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

namespace camruler::app {
namespace {

namespace fs = std::filesystem;

struct Options {
  std::string kitti, middlebury, renders, shared;
  std::string method = "patches";
  bool per_object = false;
  bool no_occlusion = false;
  double foreground_quantile = stereo::MatchOptions{}.foreground_quantile;
  int patch_grid = stereo::MatchOptions{}.patch_grid;
  bool synthetic = false;
  uint64_t seed = 1;
};

double median_of(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// --- KITTI -------------------------------------------------------------------------------

struct KittiObject {
  std::string type;
  double truncated = 0;
  int occluded = 0;
  cv::Rect2d box;              // left image, pixels
  double h = 0, w = 0, l = 0;  // metres
  cv::Vec3d location;          // bottom centre, reference camera frame, metres
  double ry = 0;
};

std::vector<KittiObject> read_kitti_labels(const std::string& path) {
  std::vector<KittiObject> objects;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    KittiObject o;
    double alpha, x1, y1, x2, y2;
    if (!(s >> o.type >> o.truncated >> o.occluded >> alpha >> x1 >> y1 >> x2 >> y2 >> o.h >> o.w >>
          o.l >> o.location[0] >> o.location[1] >> o.location[2] >> o.ry))
      continue;
    if (o.type == "DontCare") continue;
    o.box = cv::Rect2d(x1, y1, x2 - x1, y2 - y1);
    objects.push_back(o);
  }
  return objects;
}

// P2 and P3 (3x4) of a KITTI calibration file.
bool read_kitti_calib(const std::string& path, cv::Matx34d& p2, cv::Matx34d& p3) {
  std::ifstream in(path);
  std::string line;
  int found = 0;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string key;
    s >> key;
    cv::Matx34d* target = key == "P2:" ? &p2 : key == "P3:" ? &p3 : nullptr;
    if (!target) continue;
    for (int i = 0; i < 12; ++i) s >> (*target)(i / 4, i % 4);
    found += bool(s);
  }
  return found == 2;
}

// The labelled 3D boxes in camera 2's frame. P2 = K [I | t] with t = K^-1 P2(:, 3): the label's
// reference-camera location plus t is in camera 2's frame (rectified: same axes).
std::vector<stereo::UprightBox> boxes_in_camera2(const std::vector<KittiObject>& objects,
                                                 const cv::Matx34d& p2) {
  const double tz = p2(2, 3);
  const cv::Vec3d t((p2(0, 3) - p2(0, 2) * tz) / p2(0, 0), (p2(1, 3) - p2(1, 2) * tz) / p2(1, 1),
                    tz);
  std::vector<stereo::UprightBox> boxes;
  for (const KittiObject& o : objects) boxes.push_back({o.location + t, o.h, o.w, o.l, o.ry});
  return boxes;
}

struct KittiRow {
  std::string frame, type;
  int occluded = 0;
  double truncated = 0;
  double box_height_px = 0;
  double truth_m = 0, center_m = 0, estimate_m = 0, disparity = 0, score = 0;
  double truth_occluded_percent = 0;  // rays through the 2D box that hit another box first
  bool truth_hidden = false;          // no ray sees the box first: the truth is its hidden surface
  bool matched = false;
  std::string reason, matched_by;
};

int eval_kitti(const std::string& dir, const stereo::MatchOptions& match, bool occlusion,
               bool per_object) {
  const fs::path root(dir);
  if (!fs::exists(root / "label_2")) {
    std::cerr << "camruler eval stereo: " << dir << " has no label_2 folder (KITTI layout)\n";
    return kExitInput;
  }
  std::vector<std::string> frames;
  for (const auto& e : fs::directory_iterator(root / "label_2"))
    if (e.path().extension() == ".txt") frames.push_back(e.path().stem().string());
  std::sort(frames.begin(), frames.end());
  std::vector<KittiRow> rows;
  int without_truth = 0;
  for (const std::string& id : frames) {
    cv::Matx34d p2, p3;
    if (!read_kitti_calib((root / "calib" / (id + ".txt")).string(), p2, p3)) {
      std::cerr << "camruler eval stereo: " << id << ": calib lacks P2/P3, skipped\n";
      continue;
    }
    auto find_image = [&](const char* sub) {
      for (const char* ext : {".png", ".jpg"}) {
        const fs::path p = root / sub / (id + ext);
        if (fs::exists(p)) return p.string();
      }
      return std::string();
    };
    auto left = io::load_image(find_image("image_2")),
         right = io::load_image(find_image("image_3"));
    if (!std::holds_alternative<cv::Mat>(left) || !std::holds_alternative<cv::Mat>(right)) {
      std::cerr << "camruler eval stereo: " << id << ": images unreadable, skipped\n";
      continue;
    }
    cv::Mat lg, rg;
    cv::cvtColor(std::get<cv::Mat>(left), lg, cv::COLOR_BGR2GRAY);
    cv::cvtColor(std::get<cv::Mat>(right), rg, cv::COLOR_BGR2GRAY);
    const double f = p2(0, 0);
    const double baseline_m = (p2(0, 3) - p3(0, 3)) / f;
    const stereo::DistanceModel model = stereo::DistanceModel::pinhole(f, baseline_m * 1000);
    const std::vector<KittiObject> objects =
        read_kitti_labels((root / "label_2" / (id + ".txt")).string());
    const std::vector<stereo::UprightBox> boxes = boxes_in_camera2(objects, p2);
    std::vector<cv::Rect2d> boxes_in_left;
    for (const KittiObject& o : objects) boxes_in_left.push_back(o.box);
    const std::vector<stereo::StereoMatch> matches =
        occlusion ? stereo::match_boxes_in_right(lg, rg, boxes_in_left, match) : [&] {
          std::vector<stereo::StereoMatch> v;
          for (const cv::Rect2d& b : boxes_in_left)
            v.push_back(stereo::match_in_right(lg, rg, b, match));
          return v;
        }();
    for (size_t i = 0; i < objects.size(); ++i) {
      const KittiObject& o = objects[i];
      KittiRow row;
      row.frame = id;
      row.type = o.type;
      row.occluded = o.occluded;
      row.truncated = o.truncated;
      row.box_height_px = o.box.height;
      row.center_m = boxes[i].bottom_centre_in_camera[2];
      const stereo::VisibleSurface truth =
          stereo::visible_surface_depth(boxes, i, o.box, f, p2(1, 1), p2(0, 2), p2(1, 2));
      if (!truth.depth) {  // no ray reaches the labelled box: nothing to score against
        ++without_truth;
        continue;
      }
      row.truth_m = *truth.depth;
      row.truth_occluded_percent = 100.0 * truth.rays_occluded / std::max(1, truth.rays_hit);
      row.truth_hidden = truth.hidden;
      const stereo::StereoMatch& m = matches[i];
      row.matched = m.matched;
      row.reason = m.reason;
      row.matched_by = m.matched_by;
      row.score = m.score;
      if (m.matched) {
        row.disparity = m.disparity_px;
        if (auto e = model.estimate(m.disparity_px, o.box.width, o.box.height))
          row.estimate_m = e->distance_mm / 1000;
        else {
          row.matched = false;
          row.reason = "the model has no distance for this disparity";
        }
      }
      rows.push_back(row);
    }
  }
  std::cout << "KITTI (" << dir << "): " << frames.size() << " frames, " << rows.size()
            << " labelled objects, left boxes from label_2, NCC method "
            << stereo::match_method_name(match.method) << ", pinhole Z = f B / d\n";
  if (without_truth > 0)
    std::cout << without_truth
              << " labelled objects left out: no ray through their 2D box reaches their 3D box\n";
  if (per_object) {
    // occl%: share of the rays through the 2D box that hit another labelled box first (left out
    // of the truth); an H marks a box the labels say is hidden entirely.
    std::cout << "frame   type        occ trunc occl%  truth_m centre_m estimate_m disparity "
                 "score   acc%\n";
    for (const KittiRow& r : rows) {
      char line[160];
      std::snprintf(line, sizeof line, "%-7s %-11s %-3d %5.2f %4.0f%s %8.2f %8.2f ",
                    r.frame.c_str(), r.type.c_str(), r.occluded, r.truncated,
                    r.truth_occluded_percent, r.truth_hidden ? "H" : " ", r.truth_m, r.center_m);
      std::cout << line;
      if (r.matched) {
        std::snprintf(line, sizeof line, "%10.2f %9.2f %5.2f %6.1f", r.estimate_m, r.disparity,
                      r.score, stereo::accuracy_percent(r.estimate_m, r.truth_m));
        std::cout << line << (r.matched_by == "patches" ? "" : "  by " + r.matched_by) << "\n";
      } else {
        std::cout << "unmatched: " << r.reason << "\n";
      }
    }
  }
  std::map<std::string, std::vector<double>> by_class;
  std::vector<double> all, all_center;
  int unmatched = 0;
  for (const KittiRow& r : rows) {
    if (!r.matched) {
      ++unmatched;
      continue;
    }
    const double acc = stereo::accuracy_percent(r.estimate_m, r.truth_m);
    all.push_back(acc);
    all_center.push_back(stereo::accuracy_percent(r.estimate_m, r.center_m));
    by_class[r.type].push_back(acc);
  }
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? std::nan("") : s / double(v.size());
  };
  std::cout << "class        objects  mean distance accuracy (visible surface)\n";
  for (const auto& [type, v] : by_class)
    std::cout << type << std::string(std::max<size_t>(1, 13 - type.size()), ' ') << v.size()
              << "        " << fixed(mean(v), 2) << "%\n";
  std::cout << "all          " << all.size() << "       " << fixed(mean(all), 2) << "%   (median "
            << fixed(median_of(all), 2)
            << "%; against the box centre instead: " << fixed(mean(all_center), 2) << "%)\n";
  std::vector<double> visible;
  for (const KittiRow& r : rows)
    if (r.matched && r.occluded <= 1 && r.truncated < 0.5)
      visible.push_back(stereo::accuracy_percent(r.estimate_m, r.truth_m));
  std::cout << "visible      " << visible.size() << "       " << fixed(mean(visible), 2)
            << "%   (objects not largely occluded, occluded 0-1, and truncated < 0.5)\n";
  // KITTI's own benchmark levels (cumulative; truncated over 0.5 is in none of them).
  for (stereo::KittiDifficulty level :
       {stereo::KittiDifficulty::kEasy, stereo::KittiDifficulty::kModerate,
        stereo::KittiDifficulty::kHard}) {
    std::vector<double> v;
    int missed = 0;
    for (const KittiRow& r : rows) {
      if (!stereo::in_kitti_difficulty(r.box_height_px, r.occluded, r.truncated, level)) continue;
      if (!r.matched) {
        ++missed;
        continue;
      }
      v.push_back(stereo::accuracy_percent(r.estimate_m, r.truth_m));
    }
    const std::string name = stereo::kitti_difficulty_name(level);
    std::cout << name << std::string(13 - name.size(), ' ') << v.size() << "       "
              << fixed(mean(v), 2) << "%   (KITTI " << name << ": "
              << (level == stereo::KittiDifficulty::kEasy
                      ? "height >= 40 px, occluded 0, truncated <= 0.15"
                  : level == stereo::KittiDifficulty::kModerate
                      ? "height >= 25 px, occluded <= 1, truncated <= 0.30"
                      : "height >= 25 px, occluded <= 2, truncated <= 0.50")
              << "; " << missed << " unmatched)\n";
  }
  std::cout << "unmatched    " << unmatched << " (reported, not measured)\n";
  return kExitOk;
}

// --- Middlebury ------------------------------------------------------------------------------

std::optional<cv::Mat> read_pfm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string kind;
  int w = 0, h = 0;
  double scale = 0;
  if (!(in >> kind >> w >> h >> scale) || kind != "Pf" || w <= 0 || h <= 0) return std::nullopt;
  in.get();
  cv::Mat m(h, w, CV_32F);
  for (int r = h - 1; r >= 0; --r)  // PFM rows run bottom to top
    if (!in.read(reinterpret_cast<char*>(m.ptr<float>(r)), std::streamsize(w * sizeof(float))))
      return std::nullopt;
  if (scale > 0) {  // big-endian
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c) {
        auto* b = reinterpret_cast<unsigned char*>(&m.at<float>(r, c));
        std::swap(b[0], b[3]);
        std::swap(b[1], b[2]);
      }
  }
  return m;
}

int eval_middlebury(const std::string& dir, stereo::MatchOptions match) {
  std::vector<fs::path> scenes;
  for (const auto& e : fs::directory_iterator(dir))
    if (fs::exists(e.path() / "disp0GT.pfm")) scenes.push_back(e.path());
  std::sort(scenes.begin(), scenes.end());
  if (scenes.empty()) {
    std::cerr << "camruler eval stereo: no Middlebury scenes (disp0GT.pfm) in " << dir << "\n";
    return kExitInput;
  }
  match.method = stereo::MatchMethod::kWholeBox;
  match.band_px = 1;
  constexpr int kPatch = 21, kStep = 24;
  std::cout << "Middlebury (" << dir << "): NCC disparity at sample points (" << kPatch << "x"
            << kPatch << " px templates every " << kStep << " px, non-occluded, textured), gate "
            << fixed(match.min_score, 2) << "\n";
  std::cout
      << "scene          points matched  mean |err| px  median px  within 1 px  within 0.5 px  "
         "signed median px (within 1 px)\n";
  for (const fs::path& scene : scenes) {
    const cv::Mat l = cv::imread((scene / "im0.png").string(), cv::IMREAD_GRAYSCALE);
    const cv::Mat r = cv::imread((scene / "im1.png").string(), cv::IMREAD_GRAYSCALE);
    const cv::Mat mask = cv::imread((scene / "mask0nocc.png").string(), cv::IMREAD_GRAYSCALE);
    const auto gt = read_pfm((scene / "disp0GT.pfm").string());
    if (l.empty() || r.empty() || !gt || gt->size() != l.size()) {
      std::cerr << "camruler eval stereo: " << scene << ": unreadable images or ground truth\n";
      continue;
    }
    int points = 0, matched = 0, within1 = 0, within05 = 0;
    std::vector<double> errors, signed_close;  // signed: measured - true, of the good matches
    for (int y = kPatch; y + kPatch < l.rows; y += kStep)
      for (int x = kPatch; x + kPatch < l.cols; x += kStep) {
        const float d = gt->at<float>(y, x);
        if (!std::isfinite(d) || d <= 0) continue;
        if (!mask.empty() && mask.at<uchar>(y, x) != 255) continue;
        const cv::Rect2d box(x - kPatch / 2, y - kPatch / 2, kPatch, kPatch);
        cv::Scalar mean, sd;
        cv::meanStdDev(l(cv::Rect(box)), mean, sd);
        if (sd[0] < 4) continue;  // flat: no texture to match
        ++points;
        const stereo::StereoMatch m = stereo::match_in_right(l, r, box, match);
        if (!m.matched) continue;
        ++matched;
        const double err = std::abs(m.disparity_px - d);
        errors.push_back(err);
        if (err <= 1) signed_close.push_back(m.disparity_px - d);
        within1 += err <= 1;
        within05 += err <= 0.5;
      }
    double mean_err = 0;
    for (double e : errors) mean_err += e;
    mean_err = errors.empty() ? std::nan("") : mean_err / double(errors.size());
    const std::string name = scene.filename().string();
    std::cout << name << std::string(std::max<size_t>(1, 15 - name.size()), ' ') << points << "    "
              << matched << "      " << fixed(mean_err, 2) << "           "
              << fixed(median_of(errors), 2) << "       "
              << fixed(100.0 * within1 / std::max(1, matched), 1) << "%       "
              << fixed(100.0 * within05 / std::max(1, matched), 1) << "%         "
              << fixed(median_of(signed_close), 3) << "\n";
  }
  return kExitOk;
}

// --- generated scenes --------------------------------------------------------------------------

int eval_synthetic(uint64_t seed, const stereo::MatchOptions& match) {
  const char* names[] = {"pinhole", "linear", "mlp"};
  std::cout << "Generated stereo scenes: 640x480, f = 550 px, baseline 75 mm, reference object "
               "200 x 150 mm at 50, 65, ..., 200 cm; test objects 120x90, 160x110, 90x140 mm "
               "across the image at 50, 60, ..., 200 cm; exact boxes, NCC method "
            << stereo::match_method_name(match.method) << "\n";
  int rc = kExitOk;
  for (bool calibrated : {true, false}) {
    stereo::SyntheticStereoOptions options;
    options.calibrated = calibrated;
    options.seed = seed;
    options.match.method = match.method;
    const stereo::SyntheticStereoReport r = stereo::evaluate_synthetic_stereo(options);
    std::cout << "\n"
              << (calibrated ? "calibrated (rectified with the rig's calibration)"
                             : "uncalibrated (raw frames: right camera turned ~0.4 deg, "
                               "k1 = -0.06; pinhole with the nominal f and B)")
              << "\n";
    if (!r.ok) {
      std::cout << "failed: " << r.reason << "\n";
      rc = kExitPartial;
      continue;
    }
    std::cout << "mlp training loss (MSE on standardised log outputs) "
              << fixed(r.mlp.final_loss, 5) << " after " << r.mlp.loss_per_epoch.size()
              << " epochs\n";
    std::cout << "distance_cm  objects  distance error % (pinhole  linear  mlp)\n";
    std::map<int, std::vector<const stereo::SyntheticObjectResult*>> by_distance;
    for (const auto& obj : r.objects)
      by_distance[int(std::lround(obj.distance_mm / 10))].push_back(&obj);
    std::array<std::array<std::vector<double>, 3>, 3> acc;  // model, quantity
    int unmatched = 0;
    for (const auto& [cm, objs] : by_distance) {
      std::array<std::vector<double>, 3> err;
      for (const auto* obj : objs) {
        if (!obj->matched) {
          ++unmatched;
          continue;
        }
        for (int m = 0; m < 3; ++m) {
          const auto& e = obj->estimates[size_t(m)];
          if (!e) continue;
          err[size_t(m)].push_back(100 -
                                   stereo::accuracy_percent(e->distance_mm, obj->distance_mm));
          acc[size_t(m)][0].push_back(stereo::accuracy_percent(e->distance_mm, obj->distance_mm));
          acc[size_t(m)][1].push_back(stereo::accuracy_percent(e->width_mm, obj->width_mm));
          acc[size_t(m)][2].push_back(stereo::accuracy_percent(e->height_mm, obj->height_mm));
        }
      }
      auto mean = [](const std::vector<double>& v) {
        double sum = 0;
        for (double x : v) sum += x;
        return v.empty() ? std::nan("") : sum / double(v.size());
      };
      std::cout << "  " << cm << (cm < 100 ? "         " : "        ") << objs.size() << "        "
                << fixed(mean(err[0]), 2) << "    " << fixed(mean(err[1]), 2) << "    "
                << fixed(mean(err[2]), 2) << "\n";
    }
    std::cout << "model     mean accuracy: distance  width   height\n";
    for (int m = 0; m < 3; ++m) {
      auto mean = [](const std::vector<double>& v) {
        double sum = 0;
        for (double x : v) sum += x;
        return v.empty() ? std::nan("") : sum / double(v.size());
      };
      std::cout << names[m] << std::string(10 - std::string(names[m]).size(), ' ')
                << "               " << fixed(mean(acc[size_t(m)][0]), 2) << "%   "
                << fixed(mean(acc[size_t(m)][1]), 2) << "%  " << fixed(mean(acc[size_t(m)][2]), 2)
                << "%\n";
    }
    std::cout << "unmatched objects: " << unmatched << "\n";
  }
  return rc;
}

RunFn setup_eval_stereo(CLI::App& sub) {
  auto o = std::make_shared<Options>();
  sub.add_option("--kitti", o->kitti, "KITTI object folder (image_2 image_3 calib label_2)");
  sub.add_option("--middlebury", o->middlebury, "folder of Middlebury 2014 scenes");
  sub.add_option("--renders", o->renders,
                 "folder of rendered stereo pairs with synth-gt/1 truth (NNNN.json, NNNN.jpg, "
                 "NNNN_right.jpg)");
  sub.add_option("--shared", o->shared,
                 "shared data folder: uses data/kitti_dev, data/middlebury_dev, data/stereo_dev");
  sub.add_option("--method", o->method,
                 "NCC matching: patches (the whole box where too few match) or box (the paper's)")
      ->capture_default_str();
  sub.add_flag("--per-object", o->per_object, "print every object (KITTI, renders)");
  sub.add_option("--foreground-quantile", o->foreground_quantile,
                 "KITTI, patches: the quantile of the mode's cluster reported (0.5 median, 1 max)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  sub.add_option("--patch-grid", o->patch_grid, "KITTI, patches: N x N patches per box")
      ->capture_default_str()
      ->check(CLI::Range(2, 16));
  sub.add_flag("--no-occlusion", o->no_occlusion,
               "KITTI: match each box on its own, without leaving out the overlap with boxes in "
               "front of it");
  sub.add_flag("--synthetic", o->synthetic, "the paper's tables on generated stereo scenes");
  sub.add_option("--seed", o->seed, "seed of the generated scenes")->capture_default_str();
  return [o] {
    std::string kitti = o->kitti, middlebury = o->middlebury, renders = o->renders;
    if (!o->shared.empty()) {
      if (kitti.empty()) kitti = (fs::path(o->shared) / "data" / "kitti_dev").string();
      if (middlebury.empty())
        middlebury = (fs::path(o->shared) / "data" / "middlebury_dev").string();
      if (renders.empty()) renders = (fs::path(o->shared) / "data" / "stereo_dev").string();
    }
    if (kitti.empty() && middlebury.empty() && renders.empty() && !o->synthetic) {
      std::cerr << "camruler eval stereo: give --synthetic, --kitti, --middlebury, --renders or "
                   "--shared.\n";
      return int(kExitUsage);
    }
    stereo::MatchOptions match;
    if (o->method == "box")
      match.method = stereo::MatchMethod::kWholeBox;
    else if (o->method == "patches")
      match.method = stereo::MatchMethod::kPatches;
    else {
      std::cerr << "camruler eval stereo: --method is patches or box.\n";
      return int(kExitUsage);
    }
    match.band_px = 2;
    match.foreground_quantile = o->foreground_quantile;
    match.patch_grid = o->patch_grid;
    int rc = kExitOk;
    if (o->synthetic) {
      rc = std::max(rc, eval_synthetic(o->seed, match));
      if (!kitti.empty() || !middlebury.empty()) std::cout << "\n";
    }
    if (!kitti.empty()) {
      if (!fs::exists(kitti)) {
        std::cerr << "camruler eval stereo: " << kitti << " does not exist\n";
        return int(kExitInput);
      }
      rc = std::max(rc, eval_kitti(kitti, match, !o->no_occlusion, o->per_object));
    }
    if (!renders.empty()) {
      if (!fs::is_directory(renders)) {
        std::cerr << "camruler eval stereo: " << renders << " is not a folder\n";
        return int(kExitInput);
      }
      if (!kitti.empty()) std::cout << "\n";
      rc = std::max(rc, eval_stereo_renders(renders, match, o->per_object));
    }
    if (!middlebury.empty()) {
      if (!fs::exists(middlebury)) {
        std::cerr << "camruler eval stereo: " << middlebury << " does not exist\n";
        return int(kExitInput);
      }
      std::cout << "\n";
      rc = std::max(rc, eval_middlebury(middlebury, match));
    }
    return rc;
  };
}

const bool registered = register_command(
    {"eval stereo", "Stereo accuracy on KITTI, Middlebury and generated stereo scenes",
     &setup_eval_stereo});

}  // namespace
}  // namespace camruler::app
