#include "camruler/eval/stereo_synthetic_evaluation.h"

#include "camruler/stereo/board_calibration.h"
#include "camruler/stereo/rectifier.h"
#include "camruler/synth/stereo_scene.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

namespace camruler::eval {

namespace {

struct PlacedObject {
  double cx_frac, cy_frac;  // centre as a fraction of the view's half-width / half-height
  double w_mm, h_mm;
};

stereo::StereoCalibration exact_calibration(const synth::StereoRigSpec& rig) {
  stereo::StereoCalibration c;
  c.image_size = cv::Size(rig.left.width, rig.left.height);
  const synth::PinholeCamera right = rig.right();
  c.left_camera_matrix = cv::Mat(rig.left.intrinsics()).clone();
  c.right_camera_matrix = cv::Mat(right.intrinsics()).clone();
  c.left_distortion = cv::Mat(1, 5, CV_64F);
  c.right_distortion = cv::Mat(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) {
    c.left_distortion.at<double>(i) = rig.left.distortion[i];
    c.right_distortion.at<double>(i) = right.distortion[i];
  }
  c.rotation_right_from_left = cv::Mat(rig.rotation_right_from_left()).clone();
  c.translation_right_from_left = cv::Mat(rig.translation_right_from_left()).clone();
  stereo::compute_rectification(c, 0);
  return c;
}

// Bounding box of an object's outline in the left image (rectified coordinates when calib).
cv::Rect2d left_box(const std::vector<cv::Point2d>& outline, const synth::PinholeCamera& cam,
                    const stereo::StereoCalibration* calib, double z) {
  std::vector<cv::Point2f> pts;
  for (size_t i = 0; i < outline.size(); ++i) {
    // Dense samples along the edges: distortion bends straight edges.
    const cv::Point2d a = outline[i], b = outline[(i + 1) % outline.size()];
    for (int k = 0; k < 16; ++k) {
      const cv::Point2d p = a + (b - a) * (k / 16.0);
      if (auto q = cam.project({p.x, p.y, z})) pts.emplace_back(float(q->x), float(q->y));
    }
  }
  if (calib) {
    std::vector<cv::Point2f> rect;
    cv::undistortPoints(pts, rect, calib->left_camera_matrix, calib->left_distortion,
                        calib->left_rectification, calib->left_projection);
    pts = rect;
  }
  return cv::boundingRect(pts);  // integer bounds, as a detector's box would be
}

}  // namespace

SyntheticStereoReport evaluate_synthetic_stereo(const SyntheticStereoOptions& o) {
  SyntheticStereoReport report;
  std::vector<double> ref = o.reference_distances_mm, test = o.test_distances_mm;
  if (ref.empty())
    for (double z = 500; z <= 2000; z += 150) ref.push_back(z);
  if (test.empty())
    for (double z = 500; z <= 2000; z += 100) test.push_back(z);
  stereo::MatchOptions match = o.match;
  // The generated objects are untextured: their outline against the table carries the match.
  match.margin_fraction = std::max(match.margin_fraction, 0.15);
  if (!o.calibrated) match.band_px = std::max(match.band_px, o.height / 20);

  auto make_rig = [&](double height_mm) {
    synth::StereoRigSpec rig =
        synth::downward_rig(height_mm, {0, 0}, o.focal_px, o.width, o.height, o.baseline_mm);
    rig.left.distortion = o.distortion;
    rig.right_rotation_rad = o.right_rotation_rad;
    return rig;
  };
  // Measures the objects of one scene; returns per object (matched, disparity, box).
  struct Seen {
    stereo::StereoMatch match;
    cv::Rect2d box;
  };
  auto shoot = [&](double height_mm, const std::vector<PlacedObject>& objects, uint64_t seed,
                   std::vector<Seen>& seen, stereo::StereoCalibration& calib_out) {
    const synth::StereoRigSpec rig = make_rig(height_mm);
    synth::SceneSpec spec;
    spec.texture_seed = seed;
    spec.noise_seed = seed * 2 + 1;
    spec.lighting_seed = seed;
    const double half_w = height_mm * (o.width / 2.0) / o.focal_px;
    const double half_h = height_mm * (o.height / 2.0) / o.focal_px;
    std::vector<std::vector<cv::Point2d>> outlines;
    for (size_t i = 0; i < objects.size(); ++i) {
      const PlacedObject& p = objects[i];
      const double x = p.cx_frac * half_w, y = p.cy_frac * half_h;
      synth::FlatObject f;
      f.kind = "rectangle";
      f.outline_in_world = {{x - p.w_mm / 2, y - p.h_mm / 2},
                            {x + p.w_mm / 2, y - p.h_mm / 2},
                            {x + p.w_mm / 2, y + p.h_mm / 2},
                            {x - p.w_mm / 2, y + p.h_mm / 2}};
      f.bgr = cv::Vec3d(30 + 40 * double(i), 50, 90 + 50 * double(i % 2));
      outlines.push_back(f.outline_in_world);
      spec.flat_objects.push_back(f);
    }
    const synth::RenderedStereo views = synth::render_stereo(spec, rig);
    cv::Mat left = views.left, right = views.right;
    stereo::StereoCalibration calib = exact_calibration(rig);
    if (o.calibrated) {
      stereo::Rectifier rectifier(calib);
      rectifier.rectify(views.left, views.right, left, right);
    }
    cv::Mat lg, rg;
    cv::cvtColor(left, lg, cv::COLOR_BGR2GRAY);
    cv::cvtColor(right, rg, cv::COLOR_BGR2GRAY);
    seen.clear();
    for (size_t i = 0; i < objects.size(); ++i) {
      const double thickness = spec.flat_objects[i].thickness_mm;
      const cv::Rect2d box =
          left_box(outlines[i], rig.left, o.calibrated ? &calib : nullptr, thickness);
      seen.push_back({stereo::match_in_right(lg, rg, box, match), box});
    }
    calib_out = calib;
  };

  stereo::StereoCalibration calib;
  std::vector<Seen> seen;
  uint64_t seed = o.seed * 1000;
  for (double z : ref) {
    shoot(z, {{0, 0, o.reference_width_mm, o.reference_height_mm}}, ++seed, seen, calib);
    if (!seen[0].match.matched) {
      report.reason = "the reference object at " + std::to_string(int(z)) +
                      " mm was not matched: " + seen[0].match.reason;
      return report;
    }
    report.reference.push_back({z - 0.3, seen[0].match.disparity_px, seen[0].box.width,
                                seen[0].box.height, o.reference_width_mm, o.reference_height_mm});
  }
  report.pinhole = o.calibrated ? stereo::DistanceModel::pinhole(calib.focal_px(), calib.baseline())
                                : stereo::DistanceModel::pinhole(o.focal_px, o.baseline_mm);
  report.linear = stereo::fit_model(stereo::ModelKind::kLinear, report.reference, o.fit);
  report.mlp = stereo::fit_model(stereo::ModelKind::kMlp, report.reference, o.fit);
  if (!report.linear.ok || !report.mlp.ok) {
    report.reason = "fitting failed: " + report.linear.reason + report.mlp.reason;
    return report;
  }
  // Test objects: other sizes, away from the image centre.
  const std::vector<PlacedObject> tests = {
      {-0.35, -0.25, 120, 90}, {0.35, 0.25, 160, 110}, {0.0, 0.05, 90, 140}};
  for (double z : test) {
    shoot(z, tests, ++seed, seen, calib);
    for (size_t i = 0; i < tests.size(); ++i) {
      SyntheticObjectResult r;
      r.distance_mm = z - 0.3;
      r.width_mm = tests[i].w_mm;
      r.height_mm = tests[i].h_mm;
      r.matched = seen[i].match.matched;
      r.reason = seen[i].match.reason;
      if (r.matched) {
        r.disparity_px = seen[i].match.disparity_px;
        const stereo::DistanceModel* models[] = {&report.pinhole, &report.linear.model,
                                                 &report.mlp.model};
        for (int m = 0; m < 3; ++m)
          r.estimates[size_t(m)] =
              models[m]->estimate(r.disparity_px, seen[i].box.width, seen[i].box.height);
      }
      report.objects.push_back(r);
    }
  }
  report.ok = true;
  return report;
}

}  // namespace camruler::eval
