// random_scene: a valid random scene for a seed. Every draw comes from one std::mt19937_64 in a
// fixed order, so a seed reproduces the scene on any machine.
#include "camruler/synth/scene.h"
#include "camruler/synth/scene_draw.h"

#include "camruler/core/shape_metrics.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <random>

namespace camruler::synth {
namespace {

constexpr double kGapMm = 8.0;           // between objects and from the sheet edge
constexpr double kCornerClearMm = 20.0;  // overhanging objects keep away from sheet corners
constexpr int kRoundPoints = 720;        // outline points of discs and ellipses

double min_interior_angle(const Poly& p) {
  double best = 180;
  for (size_t i = 0; i < p.size(); ++i) {
    const cv::Point2d a = p[(i + p.size() - 1) % p.size()] - p[i];
    const cv::Point2d b = p[(i + 1) % p.size()] - p[i];
    const double ang = std::acos(std::clamp(a.dot(b) / (cv::norm(a) * cv::norm(b)), -1.0, 1.0));
    best = std::min(best, ang * 180 / CV_PI);
  }
  return best;
}

// A shape of the given kind centred near the origin, counter-clockwise. `scale` shrinks it when
// placement keeps failing.
Poly make_shape(Draw& draw, const std::string& kind, double max_size, double scale) {
  const double hi = std::max(15.0, std::min(120.0, max_size)) * scale;
  const double lo = std::min(15.0, hi);
  if (kind == "rectangle") {
    if (draw.chance(0.25) && hi >= 86) {
      return {{-42.8, -26.99}, {42.8, -26.99}, {42.8, 26.99}, {-42.8, 26.99}};  // ID-1 card
    }
    const double l = draw.log_uniform(lo, hi);
    const double w = std::clamp(l * draw.uniform(0.3, 1.0), std::min(10.0, l), l);
    return {{-l / 2, -w / 2}, {l / 2, -w / 2}, {l / 2, w / 2}, {-l / 2, w / 2}};
  }
  if (kind == "disc") {
    const double d = draw.log_uniform(lo, std::max(lo, std::min(hi, 80.0 * scale)));
    return ellipse_outline(d / 2, d / 2, kRoundPoints);
  }
  if (kind == "ellipse") {
    const double l = draw.log_uniform(std::max(lo, 20.0 * scale), std::max(lo, hi));
    return ellipse_outline(l / 2, l / 2 * draw.uniform(0.4, 0.85), kRoundPoints);
  }
  if (kind == "triangle") {
    const double r = draw.log_uniform(lo, hi) / std::sqrt(3.0);
    for (;;) {
      Poly p;
      for (int i = 0; i < 3; ++i) {
        const double t = i * 2 * CV_PI / 3 + draw.uniform(-0.5, 0.5);
        const double rr = r * draw.uniform(0.75, 1.0);
        p.emplace_back(rr * std::cos(t), rr * std::sin(t));
      }
      if (min_interior_angle(p) >= 25) return p;
    }
  }
  // Irregular convex polygon.
  const double r = draw.log_uniform(lo, hi) / 2;
  const int n = draw.integer(5, 8);
  std::vector<double> angles;
  for (int i = 0; i < n; ++i) angles.push_back((i + draw.uniform(-0.3, 0.3)) * 2 * CV_PI / n);
  std::vector<cv::Point2f> pts;
  for (double t : angles) {
    const double rr = r * draw.uniform(0.7, 1.0);
    pts.emplace_back(float(rr * std::cos(t)), float(rr * std::sin(t)));
  }
  std::vector<cv::Point2f> hull;
  cv::convexHull(pts, hull, false, true);
  Poly p(hull.begin(), hull.end());
  if (cv::contourArea(hull, true) < 0) std::reverse(p.begin(), p.end());
  return p;
}

double radius_of(const Poly& p) {
  double r = 0;
  for (const auto& q : p) r = std::max(r, cv::norm(q));
  return r;
}

cv::Vec3d box_colour(Draw& draw) {
  if (draw.chance(0.5)) return cv::Vec3d(70, 115, 160) * draw.uniform(0.7, 1.0);  // cardboard
  return object_colour(draw);
}

struct Region {
  bool on_sheet;          // objects lie on the sheet (else on the table around a small reference)
  double x0, y0, x1, y1;  // placement area in the sheet frame
};

bool inside_margin(const Poly& p, const Region& r, double margin) {
  for (const auto& q : p)
    if (q.x < r.x0 + margin || q.y < r.y0 + margin || q.x > r.x1 - margin || q.y > r.y1 - margin)
      return false;
  return true;
}

}  // namespace

SceneSpec random_scene(const RandomSceneOptions& options, uint64_t seed) {
  Draw draw(seed);
  SceneSpec scene;
  const int width = std::max(64, options.width), height = std::max(48, options.height);

  // Sheet, centred on the world origin at a random yaw.
  SheetPlacement sheet;
  sheet.spec = options.reference;
  sheet.yaw_rad = draw.uniform(0, 2 * CV_PI);
  const double sw = sheet.spec.short_mm, sl = sheet.spec.long_mm;
  if (!sheet.spec.is_disc()) sheet.corner_in_world = sheet.world_from_sheet({-sw / 2, -sl / 2});
  sheet.paper_bgr =
      cv::Vec3d(draw.uniform(226, 238), draw.uniform(231, 241), draw.uniform(234, 244));
  const cv::Point2d center_in_sheet =
      sheet.spec.is_disc() ? cv::Point2d(0, 0) : cv::Point2d(sw / 2, sl / 2);

  // Where objects go: on a large sheet, or around a small reference (card, coin) on the table.
  Region region;
  region.on_sheet = !sheet.spec.is_disc() && sw >= 140;
  Poly reference_obstacle;
  if (region.on_sheet) {
    region = {true, 0, 0, sw, sl};
  } else {
    const double half = std::max(120.0, 2.5 * sl);
    region = {false, center_in_sheet.x - half, center_in_sheet.y - half * 0.8,
              center_in_sheet.x + half, center_in_sheet.y + half * 0.8};
    reference_obstacle = sheet.spec.is_disc() ? ellipse_outline(sw / 2, sw / 2, 90)
                                              : Poly{{0, 0}, {sw, 0}, {sw, sl}, {0, sl}};
  }
  const double region_short = std::min(region.x1 - region.x0, region.y1 - region.y0);

  // Objects, boxes first (largest), in the sheet frame.
  struct Placed {
    std::string kind;
    Poly outline;
    bool is_box;
    double height;
    double yaw;
    cv::Point2d center;
    double length, width;
  };
  std::vector<Placed> placed;
  const int n_flat = draw.integer(std::max(0, options.min_flat_objects),
                                  std::max(options.min_flat_objects, options.max_flat_objects));
  const int n_box = options.max_boxes > 0 ? draw.integer(1, options.max_boxes) : 0;
  static const char* kKinds[] = {"rectangle", "disc", "ellipse", "triangle", "polygon"};
  for (int k = 0; k < n_box + n_flat; ++k) {
    const bool is_box = k < n_box;
    const std::string kind = is_box ? "box" : kKinds[draw.integer(0, 4)];
    const bool overhang =
        !is_box && region.on_sheet && options.allow_overhang && draw.chance(1.0 / 3);
    for (int attempt = 0; attempt < 300; ++attempt) {
      const double scale = std::max(0.3, 1.0 - attempt / 400.0);
      const double angle = draw.uniform(0, 2 * CV_PI);
      Poly local;
      double length = 0, box_width = 0, box_height = 0;
      if (is_box) {
        length = draw.uniform(30, std::min(100.0, 0.7 * region_short)) * scale;
        box_width = draw.uniform(std::min(25.0, length), length);
        box_height = draw.uniform(10, 60);
        local = {{-length / 2, -box_width / 2},
                 {length / 2, -box_width / 2},
                 {length / 2, box_width / 2},
                 {-length / 2, box_width / 2}};
      } else {
        local = make_shape(draw, kind, 0.6 * region_short, scale);
      }
      const double r = radius_of(local);
      cv::Point2d c;
      if (overhang) {
        // Centre near one edge, so the outline crosses it.
        const int edge = draw.integer(0, 3);
        const bool along_x = edge % 2 == 0;  // edges 0 (y=0) and 2 (y=long) run along x
        const double len = along_x ? sw : sl;
        if (len < 2 * (kCornerClearMm + r)) continue;
        const double t = draw.uniform(kCornerClearMm + r, len - kCornerClearMm - r);
        const double inward = draw.uniform(-0.3, 0.5) * r;
        switch (edge) {
          case 0:
            c = {t, inward};
            break;
          case 1:
            c = {sw - inward, t};
            break;
          case 2:
            c = {t, sl - inward};
            break;
          default:
            c = {inward, t};
            break;
        }
      } else {
        if (region.x1 - region.x0 < 2 * (r + kGapMm) || region.y1 - region.y0 < 2 * (r + kGapMm))
          continue;
        c = {draw.uniform(region.x0 + r + kGapMm, region.x1 - r - kGapMm),
             draw.uniform(region.y0 + r + kGapMm, region.y1 - r - kGapMm)};
      }
      Poly outline = transform(local, angle, c);
      if (overhang) {
        int in = 0, out = 0;
        for (const auto& q : outline) {
          const bool inside = q.x >= 3 && q.y >= 3 && q.x <= sw - 3 && q.y <= sl - 3;
          const bool outside = q.x < -3 || q.y < -3 || q.x > sw + 3 || q.y > sl + 3;
          in += inside;
          out += outside;
        }
        if (in == 0 || out == 0) continue;
        const cv::Point2d corners[4] = {{0, 0}, {sw, 0}, {sw, sl}, {0, sl}};
        bool clear = true;
        for (const auto& q : outline)
          for (const auto& cn : corners)
            if (cv::norm(q - cn) < kCornerClearMm) clear = false;
        if (!clear) continue;
      } else if (!inside_margin(outline, region, kGapMm)) {
        continue;
      }
      if (!reference_obstacle.empty() && separation(outline, reference_obstacle) < kGapMm) continue;
      bool ok = true;
      for (const Placed& p : placed) {
        if (cv::norm(p.center - c) > radius_of(transform(p.outline, 0, -p.center)) + r + kGapMm)
          continue;
        if (separation(outline, p.outline) < kGapMm) {
          ok = false;
          break;
        }
      }
      if (!ok) continue;
      placed.push_back({kind, outline, is_box, box_height, angle, c, length, box_width});
      break;
    }
  }
  for (const Placed& p : placed) {
    if (p.is_box) {
      BoxObject b;
      b.center_in_world = sheet.world_from_sheet(p.center);
      b.yaw_rad = p.yaw + sheet.yaw_rad;
      b.length_mm = p.length;
      b.width_mm = p.width;
      b.height_mm = p.height;
      b.bgr = box_colour(draw);
      scene.boxes.push_back(b);
    } else {
      FlatObject f;
      f.kind = p.kind;
      for (const auto& q : p.outline) f.outline_in_world.push_back(sheet.world_from_sheet(q));
      f.thickness_mm = p.kind == "disc" ? draw.uniform(0.5, 2.0) : draw.uniform(0.2, 0.8);
      f.bgr = object_colour(draw);
      scene.flat_objects.push_back(f);
    }
  }

  // Camera: frame the sheet (or the object area around a small reference).
  std::vector<cv::Point2d> frame_in_sheet;
  if (region.on_sheet)
    frame_in_sheet = {{0, 0}, {sw, 0}, {sw, sl}, {0, sl}};
  else
    frame_in_sheet = {{region.x0, region.y0},
                      {region.x1, region.y0},
                      {region.x1, region.y1},
                      {region.x0, region.y1}};
  const double frame_area = polygon_area(frame_in_sheet);
  const double frame_size = std::sqrt(frame_area);
  const cv::Point2d frame_center = (frame_in_sheet[0] + frame_in_sheet[2]) * 0.5;
  PinholeCamera cam;
  bool framed = false;
  for (int attempt = 0; attempt < 400 && !framed; ++attempt) {
    const double tilt =
        draw.uniform(options.min_tilt_deg, std::max(options.min_tilt_deg, options.max_tilt_deg)) *
        CV_PI / 180;
    const double azimuth = draw.uniform(0, 2 * CV_PI);
    const double roll = draw.uniform(0, 2 * CV_PI);
    const double f = draw.uniform(0.8, 1.3) * width;
    const double coverage = attempt < 200 ? draw.uniform(0.3, 0.55) : draw.uniform(0.2, 0.4);
    double dist = f * std::sqrt(frame_area / (coverage * width * height));
    const cv::Point2d tc = sheet.world_from_sheet(
        frame_center +
        cv::Point2d(draw.uniform(-0.08, 0.08), draw.uniform(-0.08, 0.08)) * frame_size);
    const cv::Point3d target(tc.x, tc.y, 0);
    const double dx = draw.uniform(-0.015, 0.015) * width,
                 dy = draw.uniform(-0.015, 0.015) * height;
    cv::Vec<double, 5> distortion(0, 0, 0, 0, 0);
    if (options.allow_distortion)
      distortion = {draw.uniform(-0.2, 0.1), draw.uniform(-0.04, 0.04), draw.uniform(-0.001, 0.001),
                    draw.uniform(-0.001, 0.001), 0};
    // The distance above is right for a straight-down view; foreshortening and perspective
    // change the covered area, so refine it (coverage goes as 1 / distance^2).
    for (int refine = 0; refine < 4; ++refine) {
      const cv::Point3d eye(tc.x + dist * std::sin(tilt) * std::cos(azimuth),
                            tc.y + dist * std::sin(tilt) * std::sin(azimuth),
                            dist * std::cos(tilt));
      cam = look_at(eye, target, roll, f, width, height);
      cam.cx += dx;
      cam.cy += dy;
      cam.distortion = distortion;
      std::vector<cv::Point2d> img;
      for (const auto& q : frame_in_sheet) {
        const cv::Point2d w = sheet.world_from_sheet(q);
        if (const auto p = cam.project({w.x, w.y, 0})) img.push_back(*p);
      }
      if (img.size() < 4) break;
      const double cov = polygon_area(img) / (double(width) * height);
      if (std::abs(cov / coverage - 1) < 0.02) break;
      dist *= std::sqrt(cov / coverage);
    }
    const double mx = 0.03 * width, my = 0.03 * height;
    std::vector<cv::Point2d> img;
    bool inside = true;
    for (const auto& q : frame_in_sheet) {
      const cv::Point2d w = sheet.world_from_sheet(q);
      const auto p = cam.project({w.x, w.y, 0});
      if (!p || p->x < mx || p->y < my || p->x > width - mx || p->y > height - my) {
        inside = false;
        break;
      }
      img.push_back(*p);
    }
    if (!inside) continue;
    const double cov = polygon_area(img) / (double(width) * height);
    framed = cov >= 0.2 && cov <= 0.65;
  }
  if (!framed) {
    // Never seen with the documented options; a straight-down view backing off until it fits.
    const cv::Point2d tc = sheet.world_from_sheet(frame_center);
    for (double dist = 1.2 * width * std::sqrt(frame_area / (0.3 * width * height));; dist *= 1.1) {
      cam = look_at({tc.x, tc.y, dist}, {tc.x, tc.y, 0}, 0, 1.2 * width, width, height);
      bool inside = true;
      for (const auto& q : frame_in_sheet) {
        const cv::Point2d w = sheet.world_from_sheet(q);
        const auto p = cam.project({w.x, w.y, 0});
        inside = inside && p && p->x >= 0.03 * width && p->y >= 0.03 * height &&
                 p->x <= 0.97 * width && p->y <= 0.97 * height;
      }
      if (inside) break;
    }
  }
  scene.camera = cam;
  scene.sheets.push_back(sheet);

  // Light, sensor, texture.
  scene.lighting = options.lighting ? *options.lighting : kAllLightings[draw.integer(0, 4)];
  const double elevation =
      (scene.lighting == Lighting::kControlled ? draw.uniform(65, 85) : draw.uniform(45, 75)) *
      CV_PI / 180;
  const double light_az = draw.uniform(0, 2 * CV_PI);
  scene.light_dir_in_world = {std::cos(elevation) * std::cos(light_az),
                              std::cos(elevation) * std::sin(light_az), std::sin(elevation)};
  switch (scene.lighting) {
    case Lighting::kControlled:
      scene.noise_sigma = draw.uniform(0.5, 2.0);
      break;
    case Lighting::kDaylight:
      scene.noise_sigma = draw.uniform(1.0, 3.0);
      break;
    case Lighting::kDim:
      scene.noise_sigma = draw.uniform(4.0, 8.0);
      break;
    case Lighting::kFlash:
      scene.noise_sigma = draw.uniform(1.0, 3.0);
      break;
    case Lighting::kMixed:
      scene.noise_sigma = draw.uniform(1.5, 4.0);
      break;
  }
  scene.blur_sigma_px = draw.uniform(0.3, 1.1);
  scene.jpeg_quality = draw.integer(75, 95);
  scene.supersample = 2;
  scene.light_table = options.allow_light_table && draw.chance(0.3);
  scene.texture_seed = draw.raw();
  scene.lighting_seed = draw.raw();
  scene.noise_seed = draw.raw();
  return scene;
}

}  // namespace camruler::synth
