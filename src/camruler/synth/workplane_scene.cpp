#include "camruler/synth/workplane_scene.h"

#include "camruler/core/look_at.h"
#include "camruler/solid/cuboid_fit.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <random>

namespace camruler::synth {

cv::Matx33d WorkplaneCamera::intrinsics() const {
  return {f_px, 0, (width - 1) * 0.5, 0, f_px, (height - 1) * 0.5, 0, 0, 1};
}

std::optional<cv::Point2d> WorkplaneCamera::project(const cv::Point3d& p) const {
  const cv::Vec3d c =
      cam_from_board.rotation * cv::Vec3d(p.x, p.y, p.z) + cam_from_board.translation;
  if (c[2] <= 1e-9) return std::nullopt;
  return cv::Point2d(f_px * c[0] / c[2] + (width - 1) * 0.5,
                     f_px * c[1] / c[2] + (height - 1) * 0.5);
}

cv::Point3d WorkplaneCamera::center_in_board() const {
  const cv::Vec3d c = -(cam_from_board.rotation.t() * cam_from_board.translation);
  return {c[0], c[1], c[2]};
}

double WorkplaneCamera::tilt_deg() const {
  return std::acos(std::min(1.0, std::abs(cam_from_board.rotation(2, 2)))) * 180.0 / CV_PI;
}

WorkplaneCamera look_at_board(const cv::Point3d& eye, const cv::Point3d& target, double roll_rad,
                              double f_px, int width, int height) {
  WorkplaneCamera cam;
  cam.width = width, cam.height = height, cam.f_px = f_px;
  // Image x level (along the board plane), board z up in the image; looking straight down,
  // board y up instead.
  cam.cam_from_board = camruler::look_at(eye, target, {0, 0, 1}, {0, 1, 0}, roll_rad);
  return cam;
}

std::array<cv::Point3d, 8> box_corners_in_board(const WorkplaneBox& b) {
  return solid::cuboid_corners(
      {b.center_in_board, b.yaw_rad, b.length_mm, b.width_mm, b.height_mm});
}

namespace {

// Ray against a box: entry distance and the outward normal of the face hit (board frame).
bool hit_box(const WorkplaneBox& b, const cv::Vec3d& o, const cv::Vec3d& d, double& t_hit,
             cv::Vec3d& normal) {
  const double c = std::cos(b.yaw_rad), s = std::sin(b.yaw_rad);
  const cv::Vec3d ol(c * (o[0] - b.center_in_board.x) + s * (o[1] - b.center_in_board.y),
                     -s * (o[0] - b.center_in_board.x) + c * (o[1] - b.center_in_board.y), o[2]);
  const cv::Vec3d dl(c * d[0] + s * d[1], -s * d[0] + c * d[1], d[2]);
  const double lo[3] = {-b.length_mm / 2, -b.width_mm / 2, 0};
  const double hi[3] = {b.length_mm / 2, b.width_mm / 2, b.height_mm};
  double t0 = -1e300, t1 = 1e300;
  int axis = -1;
  double sign = 0;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(dl[a]) < 1e-12) {
      if (ol[a] < lo[a] || ol[a] > hi[a]) return false;
      continue;
    }
    double ta = (lo[a] - ol[a]) / dl[a], tb = (hi[a] - ol[a]) / dl[a];
    double sa = -1;
    if (ta > tb) std::swap(ta, tb), sa = 1;
    if (ta > t0) t0 = ta, axis = a, sign = sa;
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  if (t0 <= 1e-9 || axis < 0) return false;
  t_hit = t0;
  cv::Vec3d nl(0, 0, 0);
  nl[axis] = sign;
  normal = cv::Vec3d(c * nl[0] - s * nl[1], s * nl[0] + c * nl[1], nl[2]);
  return true;
}

cv::Vec3d plane_albedo(const WorkplaneSceneSpec& spec, double x, double y) {
  const double sx = spec.board_squares_x * spec.square_mm,
               sy = spec.board_squares_y * spec.square_mm;
  if (x >= 0 && y >= 0 && x < sx && y < sy) {
    const int parity =
        (int(std::floor(x / spec.square_mm)) + int(std::floor(y / spec.square_mm))) % 2;
    return parity == 0 ? cv::Vec3d(32, 32, 34) : cv::Vec3d(226, 228, 228);
  }
  const double m = spec.margin_mm;
  if (x >= -m && y >= -m && x < sx + m && y < sy + m) return {226, 228, 228};
  // Table: grey-brown with a gentle grain and a fine speckle (1.5 mm cells), the texture a
  // real table or mat shows through a shadow.
  const double grain = 10 * std::sin(x * 0.05 + 3 * std::sin(y * 0.011)) + 5 * std::sin(y * 0.21);
  const auto cell = [](double v) { return int64_t(std::floor(v / 1.5)); };
  uint64_t h =
      uint64_t(cell(x)) * 0x9E3779B97F4A7C15ull ^ uint64_t(cell(y)) * 0xC2B2AE3D27D4EB4Full;
  h ^= h >> 29, h *= 0xBF58476D1CE4E5B9ull, h ^= h >> 32;
  const double speckle = 24 * (double(h % 1000) / 1000.0 - 0.5);
  return {95 + grain + speckle, 115 + grain + speckle, 135 + grain + speckle};
}

}  // namespace

WorkplaneScene render_workplane(const WorkplaneSceneSpec& spec, bool with_boxes) {
  const WorkplaneCamera& cam = spec.camera;
  const std::vector<WorkplaneBox> none;
  const std::vector<WorkplaneBox>& boxes = with_boxes ? spec.boxes : none;
  cv::Vec3d light = spec.light_dir_in_board / cv::norm(spec.light_dir_in_board);
  const cv::Matx33d rt = cam.cam_from_board.rotation.t();
  const cv::Point3d eye_p = cam.center_in_board();
  const cv::Vec3d eye(eye_p.x, eye_p.y, eye_p.z);
  const double cx = (cam.width - 1) * 0.5, cy = (cam.height - 1) * 0.5;
  const int ss = std::max(1, spec.supersample);
  cv::Mat image(cam.height, cam.width, CV_32FC3);
  cv::parallel_for_(cv::Range(0, cam.height), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      cv::Vec3f* out = image.ptr<cv::Vec3f>(v);
      for (int u = 0; u < cam.width; ++u) {
        cv::Vec3d sum(0, 0, 0);
        for (int a = 0; a < ss; ++a)
          for (int b = 0; b < ss; ++b) {
            const double pu = u + (b + 0.5) / ss - 0.5, pv = v + (a + 0.5) / ss - 0.5;
            cv::Vec3d d = rt * cv::Vec3d((pu - cx) / cam.f_px, (pv - cy) / cam.f_px, 1.0);
            double t_best = 1e300;
            cv::Vec3d n(0, 0, 1), albedo;
            bool on_box = false;
            for (const WorkplaneBox& box : boxes) {
              double t;
              cv::Vec3d nb;
              if (hit_box(box, eye, d, t, nb) && t < t_best)
                t_best = t, n = nb, albedo = box.bgr, on_box = true;
            }
            if (!on_box) {
              if (d[2] >= 0) continue;  // sky: black
              t_best = -eye[2] / d[2];
              const cv::Vec3d p = eye + t_best * d;
              albedo = plane_albedo(spec, p[0], p[1]);
            }
            double direct = std::max(0.0, n.dot(light));
            if (spec.cast_shadows && direct > 0) {
              const cv::Vec3d p = eye + t_best * d + 1e-6 * n;
              for (const WorkplaneBox& box : boxes) {
                double t;
                cv::Vec3d nb;
                if (hit_box(box, p, light, t, nb)) {
                  direct = 0;
                  break;
                }
              }
            }
            const double gain = 1.0 + spec.light_gradient *
                                          ((pu / cam.width - 0.5) + 0.5 * (pv / cam.height - 0.5));
            sum += albedo * ((spec.ambient + (1 - spec.ambient) * direct) * gain);
          }
        out[u] = cv::Vec3f(sum * (1.0 / (ss * ss)));
      }
    }
  });
  if (spec.blur_sigma_px > 0) cv::GaussianBlur(image, image, cv::Size(0, 0), spec.blur_sigma_px);
  if (spec.noise_sigma > 0) {
    cv::RNG rng(spec.seed * 7919 + (with_boxes ? 1 : 0));
    cv::Mat noise(image.size(), CV_32FC3);
    rng.fill(noise, cv::RNG::NORMAL, 0, spec.noise_sigma);
    image += noise;
  }
  WorkplaneScene scene;
  image.convertTo(scene.bgr, CV_8UC3);
  scene.intrinsics = cam.intrinsics();
  scene.tilt_deg = cam.tilt_deg();
  const int ic = spec.board_squares_x - 1, ir = spec.board_squares_y - 1;
  const int gi[4] = {0, ic - 1, ic - 1, 0}, gj[4] = {0, 0, ir - 1, ir - 1};
  for (int k = 0; k < 4; ++k)
    scene.grid_corners_in_image[size_t(k)] =
        cam.project({(gi[k] + 1) * spec.square_mm, (gj[k] + 1) * spec.square_mm, 0})
            .value_or(cv::Point2d(-1, -1));
  for (const WorkplaneBox& box : boxes) {
    WorkplaneBoxTruth truth;
    truth.box = box;
    truth.center_in_image = cam.project({box.center_in_board.x, box.center_in_board.y, 0})
                                .value_or(cv::Point2d(-1, -1));
    for (const cv::Point3d& c : box_corners_in_board(box)) {
      const auto p = cam.project(c);
      truth.fully_visible = truth.fully_visible && p && p->x >= 0 && p->y >= 0 &&
                            p->x <= cam.width - 1 && p->y <= cam.height - 1;
    }
    scene.boxes.push_back(truth);
  }
  return scene;
}

namespace {

std::vector<cv::Point2f> box_hull_in_image(const WorkplaneCamera& cam, const WorkplaneBox& box) {
  std::vector<cv::Point2f> pts, hull;
  for (const cv::Point3d& c : box_corners_in_board(box))
    if (auto p = cam.project(c)) pts.emplace_back(float(p->x), float(p->y));
  if (pts.size() == 8) cv::convexHull(pts, hull);
  return hull;
}

}  // namespace

WorkplaneSceneSpec random_workplane_scene(const RandomWorkplaneOptions& o, uint64_t seed) {
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + 12345);
  auto uni = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  WorkplaneSceneSpec spec;
  spec.board_squares_x = o.board_squares_x;
  spec.board_squares_y = o.board_squares_y;
  spec.square_mm = o.square_mm;
  spec.cast_shadows = o.cast_shadows;
  spec.noise_sigma = o.noise_sigma;
  spec.seed = seed;
  const double sx = o.board_squares_x * o.square_mm, sy = o.board_squares_y * o.square_mm;
  const double tilt = uni(o.min_tilt_deg, o.max_tilt_deg) * CV_PI / 180;
  const double azimuth = uni(0, 2 * CV_PI);
  const cv::Point3d target(sx / 2 + uni(-10, 10), sy / 2 + uni(-10, 10), 0);
  const cv::Point3d dir(std::sin(tilt) * std::cos(azimuth), std::sin(tilt) * std::sin(azimuth),
                        std::cos(tilt));
  const double roll = uni(-0.2, 0.2);
  // Move back until the whole printed board is in view with a margin.
  double distance = 0.6 * o.f_px * std::hypot(sx, sy) / std::hypot(o.width, o.height);
  for (int attempt = 0; attempt < 60; ++attempt, distance *= 1.03) {
    spec.camera = look_at_board(target + dir * distance, target, roll, o.f_px, o.width, o.height);
    bool inside = true;
    for (double x : {-spec.margin_mm, sx + spec.margin_mm})
      for (double y : {-spec.margin_mm, sy + spec.margin_mm}) {
        const auto p = spec.camera.project({x, y, 0});
        inside =
            inside && p && p->x > 20 && p->y > 20 && p->x < o.width - 21 && p->y < o.height - 21;
      }
    if (inside) break;
  }
  if (o.beside_board) {
    distance *= 1.7;
    spec.camera = look_at_board(target + dir * distance, target, roll, o.f_px, o.width, o.height);
  }
  const double el = uni(55, 75) * CV_PI / 180, az = uni(0, 2 * CV_PI);
  spec.light_dir_in_board = {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                             std::sin(el)};
  spec.ambient = uni(0.45, 0.6);
  spec.light_gradient = uni(-0.2, 0.2);
  const cv::Vec3d palette[] = {{70, 110, 165}, {150, 95, 55},   {70, 150, 80}, {60, 70, 175},
                               {60, 170, 190}, {140, 140, 140}, {120, 80, 150}};
  const int count = int(uni(o.min_boxes, o.max_boxes + 0.999));
  // The ground-plane homography, to keep each box's whole image over the squares.
  std::vector<cv::Point2f> board_px;
  for (double x : {0.0, sx})
    for (double y : {0.0, sy}) {
      const auto p = spec.camera.project({x, y, 0});
      board_px.emplace_back(float(p->x), float(p->y));
    }
  const std::vector<cv::Point2f> board_mm = {
      {0, 0}, {0, float(sy)}, {float(sx), 0}, {float(sx), float(sy)}};
  const cv::Mat board_from_image = cv::getPerspectiveTransform(board_px, board_mm);
  std::vector<std::vector<cv::Point2f>> hulls;
  for (int tries = 0; tries < 400 && int(spec.boxes.size()) < count; ++tries) {
    WorkplaneBox box;
    box.length_mm = uni(o.min_side_mm, o.max_side_mm);
    box.width_mm = uni(o.min_side_mm, box.length_mm);
    box.height_mm = uni(o.min_height_mm, o.max_height_mm);
    box.yaw_rad = uni(0, CV_PI);
    // Braced lists evaluate left to right, so the draws keep their order (x first).
    if (o.beside_board)
      box.center_in_board = {uni(-0.7 * sx, 1.7 * sx), uni(-0.7 * sy, 1.7 * sy)};
    else
      box.center_in_board = {uni(0.15 * sx, 0.85 * sx), uni(0.15 * sy, 0.85 * sy)};
    box.bgr = palette[size_t(uni(0, 6.999))] * uni(0.85, 1.15);
    std::vector<cv::Point2f> hull = box_hull_in_image(spec.camera, box);
    if (hull.empty()) continue;
    std::vector<cv::Point2f> on_board;
    cv::perspectiveTransform(hull, on_board, board_from_image);
    const double m = 0.6 * o.square_mm;
    bool ok = std::all_of(on_board.begin(), on_board.end(), [&](const cv::Point2f& p) {
      return p.x > m && p.y > m && p.x < sx - m && p.y < sy - m;
    });
    if (o.beside_board) {
      // Whole image in view with a margin; footprint clear of the printed board by 10 mm.
      const double pad = spec.margin_mm + 10;
      const cv::Rect2d paper(-pad, -pad, sx + 2 * pad, sy + 2 * pad);
      ok = std::all_of(hull.begin(), hull.end(), [&](const cv::Point2f& p) {
        return p.x > 20 && p.y > 20 && p.x < o.width - 21 && p.y < o.height - 21;
      });
      for (const cv::Point3d& c : box_corners_in_board(box)) ok = ok && !paper.contains({c.x, c.y});
      const cv::Rect2d footprint(box.center_in_board.x - box.length_mm,
                                 box.center_in_board.y - box.length_mm, 2 * box.length_mm,
                                 2 * box.length_mm);
      ok = ok && (footprint & paper).area() <= 0;
    }
    // Footprints apart, and images apart by 15 px (inflate about the centroid).
    auto inflate = [](std::vector<cv::Point2f> h, float px) {
      cv::Point2f c(0, 0);
      for (auto& p : h) c += p;
      c *= 1.0f / float(h.size());
      for (auto& p : h) {
        cv::Point2f d = p - c;
        p = c + d * (1 + px / std::max(1.0f, float(cv::norm(d))));
      }
      return h;
    };
    for (const auto& other : hulls) {
      std::vector<cv::Point2f> inter;
      if (ok && cv::intersectConvexConvex(inflate(hull, 8), inflate(other, 8), inter) > 0)
        ok = false;
    }
    if (!ok) continue;
    hulls.push_back(hull);
    spec.boxes.push_back(box);
  }
  return spec;
}

cv::Mat render_empty_under_other_light(const WorkplaneSceneSpec& spec, uint64_t seed) {
  std::mt19937_64 rng(seed * 31 + 7);
  auto uni = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  WorkplaneSceneSpec other = spec;
  other.light_gradient = uni(-0.25, 0.25);
  other.ambient = std::clamp(spec.ambient * uni(0.8, 1.2), 0.3, 0.8);
  other.seed = seed + 1000003;  // its own sensor noise
  cv::Mat bgr = render_workplane(other, false).bgr;
  const double exposure = uni(0.75, 1.25);
  std::vector<cv::Mat> channels;
  cv::split(bgr, channels);
  for (cv::Mat& c : channels) c.convertTo(c, CV_8U, exposure * uni(0.92, 1.08), uni(-4, 4));
  cv::merge(channels, bgr);
  return bgr;
}

}  // namespace camruler::synth
