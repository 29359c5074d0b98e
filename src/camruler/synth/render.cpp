// render_scene: per-pixel ray casting of the table, sheets, flat objects and boxes, followed by
// the camera's optics blur, sensor noise and a JPEG round trip.
//
// Supersampled rays are cast from the camera centre through each (distorted) sub-pixel: the ideal
// ray of a distorted pixel is found by inverting the distortion model, so the rendered image has
// exactly the distortion that PinholeCamera::project (and hence the truth) applies.
#include "camruler/media/image_decoding.h"
#include "camruler/media/image_encoding.h"
#include "camruler/synth/scene.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace camruler::synth {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- procedural noise -------------------------------------------------------------------------

inline uint32_t hash2(int x, int y, uint32_t seed) {
  uint32_t h = seed ^ (uint32_t(x) * 0x27d4eb2du) ^ (uint32_t(y) * 0x165667b1u);
  h ^= h >> 15;
  h *= 0x2c1b3c6du;
  h ^= h >> 12;
  h *= 0x297a2d39u;
  h ^= h >> 15;
  return h;
}

inline float lattice(int x, int y, uint32_t seed) {
  return float(hash2(x, y, seed) & 0xffffffu) * (1.0f / 16777216.0f);
}

// Smooth value noise in [0, 1).
inline float value_noise(double x, double y, uint32_t seed) {
  const double fx = std::floor(x), fy = std::floor(y);
  const int ix = int(fx), iy = int(fy);
  float tx = float(x - fx), ty = float(y - fy);
  tx = tx * tx * (3 - 2 * tx);
  ty = ty * ty * (3 - 2 * ty);
  const float a = lattice(ix, iy, seed), b = lattice(ix + 1, iy, seed);
  const float c = lattice(ix, iy + 1, seed), d = lattice(ix + 1, iy + 1, seed);
  return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

// ---- scene preparation ------------------------------------------------------------------------

struct TablePrep {
  TableSurface kind = TableSurface::kWood;
  cv::Vec3f base;
  double cos_a = 1, sin_a = 0;
  double ring_period = 8, board_width = 140;
  uint32_t seed = 1;
};

struct SheetPrep {
  const SheetPlacement* sheet;
  double cos_y, sin_y;
  double margin_x, margin_y;  // checkerboard origin in the sheet frame
  uint32_t seed;
};

// A polygon at height z with its edges bucketed into horizontal bands, so that the point-in-
// polygon test of a 720-vertex disc looks at a handful of edges.
struct FlatPrep {
  double z;
  double x0, y0, x1, y1;
  std::vector<cv::Point2d> pts;
  int bands;
  double band_h;
  std::vector<std::vector<int>> band_edges;
  cv::Vec3f albedo;
  std::vector<FlatPrep> patches;  // printed regions, later ones on top

  bool contains(double x, double y) const {
    if (x < x0 || x > x1 || y < y0 || y > y1) return false;
    const int b = std::clamp(int((y - y0) / band_h), 0, bands - 1);
    bool in = false;
    const size_t n = pts.size();
    for (int e : band_edges[b]) {
      const cv::Point2d& p = pts[e];
      const cv::Point2d& q = pts[(e + 1) % n];
      if ((p.y > y) != (q.y > y)) {
        const double xi = p.x + (y - p.y) * (q.x - p.x) / (q.y - p.y);
        if (x < xi) in = !in;
      }
    }
    return in;
  }
};

struct BoxPrep {
  double cx, cy, c, s, hl, hw, h;
  cv::Vec3f albedo;
  // Shadow candidate capsule on the table: segment from the centre away from the light, radius.
  cv::Point2d shadow_a, shadow_b;
  double shadow_r;
  cv::Rect2d in_image;  // generous image-space bounds of the box (primary rays skip it outside)
};

// A capped cylinder from axis point a to b; its bounding box gives the image bounds and the
// shadow capsule.
struct CylinderPrep {
  cv::Vec3d a, ba;  // axis start and axis vector (b - a)
  double radius;
  cv::Vec3f albedo;
  BoxPrep bounds;
};

struct LightPrep {
  Lighting kind;
  cv::Vec3d dir;  // towards the light (unit)
  double ambient, diffuse, norm;
  double exposure;
  cv::Vec3d tint_a, tint_b;
  cv::Vec2d tint_axis, gain_axis;
  double gain_amp;
  double vignette;     // natural vignetting: gain 1 - vignette * r^2
  bool flash = false;  // point light at the camera, falloff, strong vignetting, glare
  cv::Point2d glare_center;
  double glare_sigma = 1, glare_amp = 0;
  double cam_height = 1;
  double tan_cone = 0;  // half-angle of the soft-shadow cone
  bool shadows = true;
  std::vector<std::array<cv::Vec3d, 8>> jitter;  // soft-shadow light directions, a few sets
};

struct Ctx {
  const SceneSpec* spec;
  cv::Vec3d origin;
  cv::Matx33d world_from_cam;
  TablePrep table;
  std::vector<SheetPrep> sheets;
  std::vector<FlatPrep> flats;
  std::vector<BoxPrep> boxes;
  std::vector<CylinderPrep> cylinders;
  LightPrep light;
  double half_diag;
};

cv::Vec3f to_f(const cv::Vec3d& v) {
  return cv::Vec3f(float(v[0]), float(v[1]), float(v[2]));
}

// A table of the given surface; `rng` continues the texture seed's draws.
TablePrep forced_table(TablePrep t, TableSurface surface, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  t.kind = surface;
  switch (surface) {
    case TableSurface::kWood:
      t.base = to_f(cv::Vec3d(55 + 15 * u(rng), 95 + 15 * u(rng), 140 + 20 * u(rng)) *
                    (0.65 + 0.5 * u(rng)));
      t.ring_period = 5 + 9 * u(rng);
      t.board_width = 90 + 90 * u(rng);
      break;
    case TableSurface::kCloth:
      t.base = to_f(cv::Vec3d(70 + 40 * u(rng), 60 + 30 * u(rng), 45 + 60 * u(rng)));
      break;
    case TableSurface::kLight:
    case TableSurface::kAuto: {
      const double v = 196 + 18 * u(rng);
      t.kind = TableSurface::kLight;
      t.base = cv::Vec3f(float(v - 4 * u(rng)), float(v), float(v + 3 * u(rng)));
      break;
    }
    case TableSurface::kWhiteDesk: {
      // A white laminate desk: as bright as the paper, or brighter, slightly cool or warm.
      const double v = 214 + 30 * u(rng);
      t.base = cv::Vec3f(float(v + 6 * (u(rng) - 0.5)), float(v), float(v + 6 * (u(rng) - 0.5)));
      break;
    }
    case TableSurface::kBeige:
      t.base = to_f(cv::Vec3d(140 + 30 * u(rng), 175 + 25 * u(rng), 200 + 25 * u(rng)));
      break;
    case TableSurface::kSpeckledStone: {
      const double v = 150 + 70 * u(rng);
      t.base = cv::Vec3f(float(v), float(v + 3 * u(rng)), float(v + 6 * u(rng)));
      break;
    }
  }
  return t;
}

TablePrep prepare_table(const SceneSpec& spec) {
  std::mt19937_64 rng(spec.texture_seed * 0x9E3779B97F4A7C15ull + 17);
  std::uniform_real_distribution<double> u(0, 1);
  TablePrep t;
  t.seed = uint32_t(rng());
  const double angle = u(rng) * CV_PI;
  t.cos_a = std::cos(angle);
  t.sin_a = std::sin(angle);
  if (spec.table != TableSurface::kAuto) return forced_table(t, spec.table, rng);
  if (spec.light_table) {
    t.kind = TableSurface::kLight;
    const double v = 196 + 18 * u(rng);
    t.base = cv::Vec3f(float(v - 4 * u(rng)), float(v), float(v + 3 * u(rng)));
    return t;
  }
  if (u(rng) < 0.6) {
    t.kind = TableSurface::kWood;
    // Brown, from dark walnut to mid oak (BGR).
    const double k = 0.65 + 0.5 * u(rng);
    t.base = to_f(cv::Vec3d(55 + 15 * u(rng), 95 + 15 * u(rng), 140 + 20 * u(rng)) * k);
    t.ring_period = 5 + 9 * u(rng);
    t.board_width = 90 + 90 * u(rng);
  } else {
    t.kind = TableSurface::kCloth;
    // Dark grey, blue, green or red cloth.
    static const cv::Vec3d palette[] = {
        {70, 70, 72}, {105, 60, 40}, {55, 85, 45}, {45, 45, 110}, {95, 80, 70}};
    t.base = to_f(palette[rng() % 5] * (0.7 + 0.5 * u(rng)));
  }
  return t;
}

cv::Vec3f table_albedo(const TablePrep& t, double x, double y) {
  const double a = x * t.cos_a + y * t.sin_a;   // along the grain / warp
  const double b = -x * t.sin_a + y * t.cos_a;  // across
  switch (t.kind) {
    case TableSurface::kAuto:
    case TableSurface::kLight: {
      const float n = value_noise(x / 30, y / 30, t.seed);
      return t.base * (0.97f + 0.05f * n);
    }
    case TableSurface::kWhiteDesk: {
      const float n = value_noise(x / 60, y / 60, t.seed);
      return t.base * (0.985f + 0.03f * n);
    }
    case TableSurface::kBeige: {
      const float n =
          value_noise(x / 8, y / 8, t.seed) + 0.5f * value_noise(x / 1.5, y / 1.5, t.seed + 1);
      return t.base * (0.93f + 0.09f * n);
    }
    case TableSurface::kSpeckledStone: {
      // Terrazzo-like: a mottled ground with dark and light grains of 1-3 mm.
      const float ground = value_noise(x / 20, y / 20, t.seed);
      const float grain = value_noise(x / 1.6, y / 1.6, t.seed + 1);
      const float grain2 = value_noise(x / 2.7, y / 2.7, t.seed + 2);
      float k = 0.9f + 0.12f * ground;
      if (grain > 0.8f) k *= 0.45f;
      if (grain2 > 0.85f) k *= 1.2f;
      return t.base * k;
    }
    case TableSurface::kWood: {
      const double warp =
          7 * value_noise(a / 160, b / 45, t.seed) + 1.5 * value_noise(a / 40, b / 9, t.seed + 1);
      const double ring = 0.5 + 0.5 * std::sin(2 * CV_PI * (b + warp) / t.ring_period);
      const float streak = value_noise(a / 50, b / 0.6, t.seed + 2);
      const double board = std::fmod(std::abs(b), t.board_width);
      const double seam = board < 1.0 ? 0.55 : 1.0;
      const int board_id = int(std::floor(b / t.board_width));
      const float tone = 0.9f + 0.2f * lattice(board_id, 7, t.seed + 3);
      return t.base * float((0.74 + 0.18 * ring + 0.16 * streak) * seam * tone);
    }
    case TableSurface::kCloth: {
      const double weave = std::sin(2 * CV_PI * a / 1.6) * std::sin(2 * CV_PI * b / 1.6);
      const float mottle = value_noise(x / 25, y / 25, t.seed);
      const float fibre = value_noise(x / 0.5, y / 0.5, t.seed + 1);
      return t.base * float(0.8 + 0.08 * weave + 0.16 * mottle + 0.08 * fibre);
    }
  }
  return t.base;
}

FlatPrep prepare_flat(const FlatObject& obj) {
  FlatPrep f;
  f.z = obj.thickness_mm;
  f.pts = obj.outline_in_world;
  f.albedo = to_f(obj.bgr);
  f.x0 = f.y0 = kInf;
  f.x1 = f.y1 = -kInf;
  for (const auto& p : f.pts) {
    f.x0 = std::min(f.x0, p.x);
    f.x1 = std::max(f.x1, p.x);
    f.y0 = std::min(f.y0, p.y);
    f.y1 = std::max(f.y1, p.y);
  }
  const size_t n = f.pts.size();
  f.bands = std::clamp(int(n / 4), 1, 256);
  f.band_h = std::max((f.y1 - f.y0) / f.bands, 1e-9);
  f.band_edges.assign(f.bands, {});
  for (size_t e = 0; e < n; ++e) {
    const cv::Point2d& p = f.pts[e];
    const cv::Point2d& q = f.pts[(e + 1) % n];
    const int b0 = std::clamp(int((std::min(p.y, q.y) - f.y0) / f.band_h), 0, f.bands - 1);
    const int b1 = std::clamp(int((std::max(p.y, q.y) - f.y0) / f.band_h), 0, f.bands - 1);
    for (int b = b0; b <= b1; ++b) f.band_edges[b].push_back(int(e));
  }
  for (const ColourPatch& patch : obj.patches) {
    if (patch.outline_in_world.size() < 3) continue;
    FlatObject region;
    region.outline_in_world = patch.outline_in_world;
    region.thickness_mm = obj.thickness_mm;
    region.bgr = patch.bgr;
    f.patches.push_back(prepare_flat(region));
  }
  return f;
}

cv::Vec3f flat_albedo(const FlatPrep& f, double x, double y) {
  for (auto it = f.patches.rbegin(); it != f.patches.rend(); ++it)
    if (it->contains(x, y)) return it->albedo;
  return f.albedo;
}

LightPrep prepare_light(const SceneSpec& spec) {
  std::mt19937_64 rng(spec.lighting_seed * 0xD1B54A32D192ED03ull + 5);
  std::uniform_real_distribution<double> u(0, 1);
  auto unit2 = [&] {
    const double a = 2 * CV_PI * u(rng);
    return cv::Vec2d(std::cos(a), std::sin(a));
  };
  LightPrep l;
  l.kind = spec.lighting;
  l.dir = cv::normalize(spec.light_dir_in_world);
  if (l.dir[2] < 0.05) l.dir = cv::normalize(cv::Vec3d(l.dir[0], l.dir[1], 0.05));
  l.tint_a = l.tint_b = cv::Vec3d(1, 1, 1);
  l.tint_axis = unit2();
  l.gain_axis = unit2();
  l.gain_amp = 0;
  l.exposure = 1;
  l.vignette = 0.08;
  double cone_deg = 5;
  switch (spec.lighting) {
    case Lighting::kControlled:
      l.ambient = 0.7, l.diffuse = 0.3, cone_deg = 8;
      break;
    case Lighting::kDaylight:
      l.ambient = 0.3, l.diffuse = 0.7, cone_deg = 1.5;
      l.exposure = 0.85, l.gain_amp = 0.3;
      l.tint_a = l.tint_b = cv::Vec3d(1.07, 1.0, 0.9);  // BGR: cool
      break;
    case Lighting::kDim:
      l.ambient = 0.6, l.diffuse = 0.4, cone_deg = 5;
      l.exposure = 0.38, l.gain_amp = 0.15;
      l.tint_a = l.tint_b = cv::Vec3d(0.8, 0.95, 1.1);  // tungsten
      break;
    case Lighting::kFlash:
      l.ambient = 0.15, l.diffuse = 0.85;
      l.flash = true, l.shadows = false;
      l.vignette = 0;
      l.tint_a = l.tint_b = cv::Vec3d(1.02, 1.0, 0.98);
      l.glare_center = cv::Point2d(spec.camera.cx + (u(rng) - 0.5) * 0.2 * spec.camera.width,
                                   spec.camera.cy + (u(rng) - 0.5) * 0.2 * spec.camera.height);
      l.glare_sigma = (0.05 + 0.05 * u(rng)) * spec.camera.width;
      l.glare_amp = (0.35 + 0.45 * u(rng)) * 255;
      break;
    case Lighting::kMixed:
      l.ambient = 0.45, l.diffuse = 0.55, cone_deg = 5;
      l.exposure = 0.9, l.gain_amp = 0.2;
      l.tint_a = cv::Vec3d(0.78, 0.95, 1.15);  // warm lamp
      l.tint_b = cv::Vec3d(1.12, 1.0, 0.85);   // cool window
      break;
  }
  if (spec.glare_level > 0) {
    l.glare_center = spec.glare_center_px;
    l.glare_sigma = std::max(1.0, spec.glare_sigma_px);
    l.glare_amp = spec.glare_level;
  }
  l.norm = l.ambient + l.diffuse * (l.flash ? 1.0 : l.dir[2]);
  l.cam_height = std::max(1.0, spec.camera.center_in_world().z);
  // Soft shadows: 8 directions in a cone around the light, in 4 rotated sets picked per pixel.
  const cv::Vec3d ref = std::abs(l.dir[2]) < 0.9 ? cv::Vec3d(0, 0, 1) : cv::Vec3d(1, 0, 0);
  const cv::Vec3d ea = cv::normalize(l.dir.cross(ref));
  const cv::Vec3d eb = l.dir.cross(ea);
  const double tan_cone = std::tan(cone_deg * CV_PI / 180);
  l.tan_cone = tan_cone;
  for (int set = 0; set < 4; ++set) {
    std::array<cv::Vec3d, 8> dirs;
    for (int k = 0; k < 8; ++k) {
      const double rho = std::sqrt((k + 0.5) / 8) * tan_cone;
      const double phi = k * 2.39996323 + set * CV_PI / 8;
      dirs[k] = cv::normalize(l.dir + rho * (std::cos(phi) * ea + std::sin(phi) * eb));
    }
    l.jitter.push_back(dirs);
  }
  return l;
}

BoxPrep prepare_box(const BoxObject& box, const LightPrep& light, const PinholeCamera& cam) {
  BoxPrep b;
  b.cx = box.center_in_world.x;
  b.cy = box.center_in_world.y;
  b.c = std::cos(box.yaw_rad);
  b.s = std::sin(box.yaw_rad);
  b.hl = box.length_mm / 2;
  b.hw = box.width_mm / 2;
  b.h = box.height_mm;
  b.albedo = to_f(box.bgr);
  const cv::Vec3d& d = light.dir;
  const double reach = b.h / std::max(d[2], 0.05);
  b.shadow_a = {b.cx, b.cy};
  // The shadow falls away from the light: a point p is shaded when p + t * dir meets the box.
  b.shadow_b = {b.cx - d[0] * reach, b.cy - d[1] * reach};
  b.shadow_r = std::hypot(b.hl, b.hw) + reach * light.tan_cone + 2;  // jittered cone margin
  // Without distortion the projected corners bound the box exactly; with distortion straight
  // edges bend, so the bounds get a margin. A box partly behind the camera is never skipped.
  PinholeCamera ideal = cam;
  ideal.distortion = cv::Vec<double, 5>(0, 0, 0, 0, 0);
  double x0 = kInf, y0 = kInf, x1 = -kInf, y1 = -kInf;
  bool all_front = true;
  for (const cv::Point2d& q : box_footprint_in_world(box))
    for (double z : {0.0, b.h}) {
      const auto p = ideal.project({q.x, q.y, z});
      if (!p) {
        all_front = false;
        continue;
      }
      x0 = std::min(x0, p->x), y0 = std::min(y0, p->y);
      x1 = std::max(x1, p->x), y1 = std::max(y1, p->y);
    }
  if (all_front) {
    const double m = 2;
    b.in_image = cv::Rect2d(x0 - m, y0 - m, x1 - x0 + 2 * m, y1 - y0 + 2 * m);
  } else {
    b.in_image = cv::Rect2d(-1e9, -1e9, 2e9, 2e9);
  }
  return b;
}

// Slab test of a ray against a box. Returns the entry distance (> t_min) and the entry normal.
bool hit_box(const BoxPrep& b, const cv::Vec3d& o, const cv::Vec3d& d, double t_min, double& t_hit,
             cv::Vec3d* normal) {
  const double ox = o[0] - b.cx, oy = o[1] - b.cy;
  const double lo[3] = {b.c * ox + b.s * oy, -b.s * ox + b.c * oy, o[2]};
  const double ld[3] = {b.c * d[0] + b.s * d[1], -b.s * d[0] + b.c * d[1], d[2]};
  const double mn[3] = {-b.hl, -b.hw, 0}, mx[3] = {b.hl, b.hw, b.h};
  double t0 = -kInf, t1 = kInf;
  int axis = -1;
  double sign = 0;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(ld[i]) < 1e-12) {
      if (lo[i] < mn[i] || lo[i] > mx[i]) return false;
      continue;
    }
    const double inv = 1.0 / ld[i];
    double ta = (mn[i] - lo[i]) * inv, tb = (mx[i] - lo[i]) * inv;
    double sg = -1;  // entering through the min face: normal points to -axis
    if (ta > tb) {
      std::swap(ta, tb);
      sg = 1;
    }
    if (ta > t0) {
      t0 = ta;
      axis = i;
      sign = sg;
    }
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  if (t1 <= t_min) return false;
  if (t0 <= t_min) {
    // Starting inside (shadow rays from a surface point): count as a hit for shadows.
    if (normal) return false;
    t_hit = t_min;
    return true;
  }
  t_hit = t0;
  if (normal) {
    cv::Vec3d n(0, 0, 0);
    if (axis == 2) {
      n[2] = sign;
    } else {
      const double lx = axis == 0 ? sign : 0, ly = axis == 1 ? sign : 0;
      n = cv::Vec3d(b.c * lx - b.s * ly, b.s * lx + b.c * ly, 0);
    }
    *normal = n;
  }
  return true;
}

CylinderPrep prepare_cylinder(const CylinderObject& cyl, const LightPrep& light,
                              const PinholeCamera& cam) {
  CylinderPrep c;
  c.radius = cyl.diameter_mm / 2;
  c.albedo = to_f(cyl.bgr);
  if (cyl.lying) {
    const cv::Vec3d axis(std::cos(cyl.yaw_rad), std::sin(cyl.yaw_rad), 0);
    const cv::Vec3d center(cyl.center_in_world.x, cyl.center_in_world.y, c.radius);
    c.a = center - axis * (cyl.length_mm / 2);
    c.ba = axis * cyl.length_mm;
  } else {
    c.a = cv::Vec3d(cyl.center_in_world.x, cyl.center_in_world.y, 0);
    c.ba = cv::Vec3d(0, 0, cyl.length_mm);
  }
  c.bounds = prepare_box(cylinder_bounding_box(cyl), light, cam);
  return c;
}

// Nearest entry of a ray into a capped cylinder beyond t_min (body or either cap).
bool hit_cylinder(const CylinderPrep& c, const cv::Vec3d& o, const cv::Vec3d& d, double t_min,
                  double& t_hit, cv::Vec3d* normal) {
  const cv::Vec3d oc = o - c.a;
  const double baba = c.ba.dot(c.ba), bard = c.ba.dot(d), baoc = c.ba.dot(oc);
  const double k2 = baba * d.dot(d) - bard * bard;
  const double k1 = baba * oc.dot(d) - baoc * bard;
  const double k0 = baba * oc.dot(oc) - baoc * baoc - c.radius * c.radius * baba;
  double best = kInf;
  cv::Vec3d best_n;
  if (k2 > 1e-12) {
    const double disc = k1 * k1 - k2 * k0;
    if (disc >= 0) {
      const double t = (-k1 - std::sqrt(disc)) / k2;  // entry through the curved side
      const double y = baoc + t * bard;
      if (t > t_min && y > 0 && y < baba) {
        best = t;
        best_n = (oc + t * d - c.ba * (y / baba)) / c.radius;
      }
    }
  }
  if (std::abs(bard) > 1e-12) {
    for (double cap : {0.0, baba}) {
      const double t = (cap - baoc) / bard;
      if (t <= t_min || t >= best) continue;
      const cv::Vec3d q = oc + t * d - c.ba * (cap / baba);
      if (q.dot(q) <= c.radius * c.radius) {
        best = t;
        best_n = c.ba * ((cap > 0 ? 1.0 : -1.0) / std::sqrt(baba));
      }
    }
  }
  if (best == kInf) return false;
  t_hit = best;
  if (normal) *normal = best_n;
  return true;
}

double point_segment_dist(const cv::Point2d& p, const cv::Point2d& a, const cv::Point2d& b) {
  const cv::Point2d ab = b - a;
  const double len2 = ab.dot(ab);
  double t = len2 > 0 ? (p - a).dot(ab) / len2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return cv::norm(p - (a + t * ab));
}

// Fraction of the light reaching point p (0: full shadow). `self` is a box to ignore.
// Solids are numbered boxes first, then cylinders; flat objects shade only with flat_shadows.
bool in_shadow_reach(const BoxPrep& b, const cv::Vec3d& p) {
  return point_segment_dist({p[0], p[1]}, b.shadow_a, b.shadow_b) <= b.shadow_r;
}

bool flat_blocks(const FlatPrep& f, const cv::Vec3d& p, const cv::Vec3d& dir) {
  if (f.z <= p[2] + 1e-6 || dir[2] <= 1e-6) return false;
  const double t = (f.z - p[2]) / dir[2];
  return f.contains(p[0] + t * dir[0], p[1] + t * dir[1]);
}

double light_visibility(const Ctx& ctx, const cv::Vec3d& p, int self, int set) {
  const bool flats = ctx.spec->flat_shadows && !ctx.flats.empty();
  if (!ctx.light.shadows || (ctx.boxes.empty() && ctx.cylinders.empty() && !flats)) return 1;
  // Candidates within reach of p, in fixed buffers: this runs for every ray. Scenes hold a few
  // objects; past kMaxCasters the rest cast no shadow.
  constexpr int kMaxCasters = 64;
  const int n_boxes = int(ctx.boxes.size());
  int solids[kMaxCasters], n_solids = 0;
  for (int i = 0; i < n_boxes && n_solids < kMaxCasters; ++i)
    if (i != self && in_shadow_reach(ctx.boxes[i], p)) solids[n_solids++] = i;
  for (int i = 0; i < int(ctx.cylinders.size()) && n_solids < kMaxCasters; ++i)
    if (n_boxes + i != self && in_shadow_reach(ctx.cylinders[i].bounds, p))
      solids[n_solids++] = n_boxes + i;
  const FlatPrep* near_flats[kMaxCasters];
  int n_flats = 0;
  if (flats) {
    const double reach = 3.0;  // mm: flats are at most a few mm thick
    for (size_t k = 0; k < ctx.flats.size() && n_flats < kMaxCasters; ++k) {
      const FlatPrep& f = ctx.flats[k];
      if (p[0] > f.x0 - reach && p[0] < f.x1 + reach && p[1] > f.y0 - reach &&
          p[1] < f.y1 + reach && f.z > p[2] + 1e-6)
        near_flats[n_flats++] = &f;
    }
  }
  if (n_solids == 0 && n_flats == 0) return 1;
  int blocked = 0;
  for (const cv::Vec3d& dir : ctx.light.jitter[set]) {
    bool hit = false;
    for (int k = 0; k < n_solids && !hit; ++k) {
      const int i = solids[k];
      double t;
      hit = i < n_boxes ? hit_box(ctx.boxes[i], p, dir, 1e-6, t, nullptr)
                        : hit_cylinder(ctx.cylinders[i - n_boxes], p, dir, 1e-6, t, nullptr);
    }
    for (int k = 0; k < n_flats && !hit; ++k) hit = flat_blocks(*near_flats[k], p, dir);
    blocked += hit;
  }
  return 1.0 - blocked / 8.0;
}

cv::Vec3f sheet_albedo(const SheetPrep& s, const cv::Point2d& q) {
  const SheetPlacement& sh = *s.sheet;
  const float fibre = 0.988f + 0.024f * value_noise(q.x / 2.5, q.y / 2.5, s.seed);
  if (sh.pattern == SheetPattern::kCheckerboard) {
    const int i = int(std::floor((q.x - s.margin_x) / sh.square_mm));
    const int j = int(std::floor((q.y - s.margin_y) / sh.square_mm));
    const bool on_board =
        q.x >= s.margin_x && q.y >= s.margin_y && i < sh.board_cols && j < sh.board_rows;
    if (on_board && (i + j) % 2 == 0) return cv::Vec3f(22, 22, 24) * fibre;
  }
  return to_f(sh.paper_bgr) * fibre;
}

bool in_sheet(const SheetPrep& s, const cv::Point2d& point_in_world, cv::Point2d& q) {
  const SheetPlacement& sh = *s.sheet;
  const double dx = point_in_world.x - sh.corner_in_world.x;
  const double dy = point_in_world.y - sh.corner_in_world.y;
  q = cv::Point2d(s.cos_y * dx + s.sin_y * dy, -s.sin_y * dx + s.cos_y * dy);
  if (sh.spec.is_disc()) return q.dot(q) <= sh.spec.short_mm * sh.spec.short_mm / 4;
  return q.x >= 0 && q.y >= 0 && q.x <= sh.spec.short_mm && q.y <= sh.spec.long_mm;
}

// Colour (float BGR, 0..255 and beyond before clipping) seen along one ray.
// (u, v): the distorted pixel position; (iu, iv): the ideal (undistorted) one.
cv::Vec3f shade(const Ctx& ctx, const cv::Vec3d& d, double u, double v, double iu, double iv,
                int set) {
  const cv::Vec3d& o = ctx.origin;
  double t_best = kInf;
  cv::Vec3d normal(0, 0, 1);
  cv::Vec3f albedo(40, 40, 40);
  int self = -1;
  bool hit = false;
  // Nearest solid (boxes, then cylinders); `intersect` fills the entry distance and normal.
  auto try_solid = [&](const cv::Rect2d& r, const cv::Vec3f& solid_albedo, int index,
                       auto&& intersect) {
    if (iu < r.x || iv < r.y || iu > r.x + r.width || iv > r.y + r.height) return;
    double t;
    cv::Vec3d n;
    if (intersect(t, n) && t < t_best) {
      t_best = t;
      normal = n;
      albedo = solid_albedo;
      self = index;
      hit = true;
    }
  };
  for (size_t i = 0; i < ctx.boxes.size(); ++i)
    try_solid(ctx.boxes[i].in_image, ctx.boxes[i].albedo, int(i),
              [&](double& t, cv::Vec3d& n) { return hit_box(ctx.boxes[i], o, d, 0, t, &n); });
  for (size_t i = 0; i < ctx.cylinders.size(); ++i)
    try_solid(
        ctx.cylinders[i].bounds.in_image, ctx.cylinders[i].albedo, int(ctx.boxes.size() + i),
        [&](double& t, cv::Vec3d& n) { return hit_cylinder(ctx.cylinders[i], o, d, 0, t, &n); });
  if (d[2] < 0) {
    for (const FlatPrep& f : ctx.flats) {
      const double t = (f.z - o[2]) / d[2];
      if (t <= 0 || t >= t_best) continue;
      const double x = o[0] + t * d[0], y = o[1] + t * d[1];
      if (f.contains(x, y)) {
        t_best = t;
        normal = cv::Vec3d(0, 0, 1);
        albedo = flat_albedo(f, x, y);
        self = -1;
        hit = true;
      }
    }
    const double t = -o[2] / d[2];
    if (t > 0 && t < t_best) {
      const cv::Point2d p(o[0] + t * d[0], o[1] + t * d[1]);
      bool on_sheet = false;
      for (const SheetPrep& s : ctx.sheets) {
        cv::Point2d q;
        if (in_sheet(s, p, q)) {
          albedo = sheet_albedo(s, q);
          on_sheet = true;
          break;
        }
      }
      if (!on_sheet) albedo = table_albedo(ctx.table, p.x, p.y);
      t_best = t;
      normal = cv::Vec3d(0, 0, 1);
      self = -1;
      hit = true;
    }
  }
  const LightPrep& L = ctx.light;
  const double px = (u - ctx.spec->camera.cx) / ctx.half_diag;
  const double py = (v - ctx.spec->camera.cy) / ctx.half_diag;
  const double r2 = px * px + py * py;
  double irradiance;
  if (!hit) {
    irradiance = 0.5;
  } else {
    const cv::Vec3d p = o + t_best * d;
    if (L.flash) {
      const cv::Vec3d to_cam = o - p;
      const double dist = cv::norm(to_cam);
      const double ndl = std::max(0.0, normal.dot(to_cam) / dist);
      const double falloff = (L.cam_height * L.cam_height) / (dist * dist);
      irradiance = (L.ambient + L.diffuse * ndl) / L.norm * falloff;
    } else {
      const double ndl = normal.dot(L.dir);
      double vis = ndl > 0 ? light_visibility(ctx, p, self, set) : 0;
      irradiance = (L.ambient + L.diffuse * std::max(0.0, ndl) * vis) / L.norm;
    }
  }
  double gain = L.exposure;
  if (L.flash) {
    const double vig = 1.0 / (1.0 + 0.5 * r2);
    gain *= vig * vig;
  } else {
    gain *= 1.0 - L.vignette * r2;
    gain *= 1.0 + L.gain_amp * (px * L.gain_axis[0] + py * L.gain_axis[1]);
  }
  cv::Vec3d tint = L.tint_a;
  if (L.tint_a != L.tint_b) {
    const double w = std::clamp(0.5 + 0.7 * (px * L.tint_axis[0] + py * L.tint_axis[1]), 0.0, 1.0);
    tint = L.tint_a * (1 - w) + L.tint_b * w;
  }
  tint = tint.mul(ctx.spec->light_tint);
  const float k = float(irradiance * gain);
  cv::Vec3f out(albedo[0] * k * float(tint[0]), albedo[1] * k * float(tint[1]),
                albedo[2] * k * float(tint[2]));
  if (L.glare_amp > 0) {
    const double gx = u - L.glare_center.x, gy = v - L.glare_center.y;
    const float g =
        float(L.glare_amp * std::exp(-(gx * gx + gy * gy) / (2 * L.glare_sigma * L.glare_sigma)));
    out += cv::Vec3f(g, g, g);
  }
  return out;
}

// Ideal normalised coordinates (x, y) of a distorted normalised point: Newton's method on
// distort(x, y) = (xd, yd), started from `guess` (the neighbouring sub-pixel's answer, so two or
// three steps suffice), converged to 1e-12 (about 1e-9 px). Falls back to the fixed-point
// iteration of cv::undistortPoints, run to convergence, if Newton does not settle.
cv::Point2d undistort_normalized(const cv::Vec<double, 5>& k, double xd, double yd,
                                 cv::Point2d guess) {
  const double k1 = k[0], k2 = k[1], p1 = k[2], p2 = k[3], k3 = k[4];
  double x = guess.x, y = guess.y;
  for (int it = 0; it < 12; ++it) {
    const double r2 = x * x + y * y;
    const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double g = k1 + r2 * (2 * k2 + 3 * r2 * k3);  // d radial / d r2
    const double fx = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x) - xd;
    const double fy = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y - yd;
    const double jxx = radial + 2 * x * x * g + 2 * p1 * y + 6 * p2 * x;
    const double jxy = 2 * x * y * g + 2 * p1 * x + 2 * p2 * y;
    const double jyy = radial + 2 * y * y * g + 6 * p1 * y + 2 * p2 * x;
    const double det = jxx * jyy - jxy * jxy;
    if (std::abs(det) < 1e-12) break;
    const double sx = (jyy * fx - jxy * fy) / det, sy = (jxx * fy - jxy * fx) / det;
    x -= sx;
    y -= sy;
    if (std::abs(sx) + std::abs(sy) < 1e-12) return {x, y};
  }
  x = xd, y = yd;
  for (int it = 0; it < 200; ++it) {
    const double r2 = x * x + y * y;
    const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double nx = (xd - 2 * p1 * x * y - p2 * (r2 + 2 * x * x)) / radial;
    const double ny = (yd - p1 * (r2 + 2 * y * y) - 2 * p2 * x * y) / radial;
    const double change = std::abs(nx - x) + std::abs(ny - y);
    x = nx, y = ny;
    if (change < 1e-12) break;
  }
  return {x, y};
}

}  // namespace

const char* table_surface_name(TableSurface surface) {
  switch (surface) {
    case TableSurface::kAuto:
      return "auto";
    case TableSurface::kWood:
      return "wood";
    case TableSurface::kCloth:
      return "cloth";
    case TableSurface::kLight:
      return "light";
    case TableSurface::kWhiteDesk:
      return "white-desk";
    case TableSurface::kBeige:
      return "beige";
    case TableSurface::kSpeckledStone:
      return "speckled-stone";
  }
  return "auto";
}

std::optional<TableSurface> parse_table_surface(const std::string& name) {
  for (TableSurface s :
       {TableSurface::kAuto, TableSurface::kWood, TableSurface::kCloth, TableSurface::kLight,
        TableSurface::kWhiteDesk, TableSurface::kBeige, TableSurface::kSpeckledStone})
    if (name == table_surface_name(s)) return s;
  return std::nullopt;
}

TableSurface resolved_table_surface(const SceneSpec& spec) {
  return prepare_table(spec).kind;
}

RenderedScene render_scene(const SceneSpec& spec) {
  const PinholeCamera& cam = spec.camera;
  const int ss = std::max(1, spec.supersample);
  Ctx ctx;
  ctx.spec = &spec;
  const cv::Point3d c = cam.center_in_world();
  ctx.origin = cv::Vec3d(c.x, c.y, c.z);
  ctx.world_from_cam = cam.cam_from_world.rotation.t();
  ctx.table = prepare_table(spec);
  for (size_t i = 0; i < spec.sheets.size(); ++i) {
    const SheetPlacement& s = spec.sheets[i];
    SheetPrep p{&s,
                std::cos(s.yaw_rad),
                std::sin(s.yaw_rad),
                (s.spec.short_mm - s.board_cols * s.square_mm) / 2,
                (s.spec.long_mm - s.board_rows * s.square_mm) / 2,
                uint32_t(spec.texture_seed * 31 + i * 7 + 3)};
    ctx.sheets.push_back(p);
  }
  for (const FlatObject& f : spec.flat_objects)
    if (f.outline_in_world.size() >= 3) ctx.flats.push_back(prepare_flat(f));
  ctx.light = prepare_light(spec);
  for (const BoxObject& b : spec.boxes) ctx.boxes.push_back(prepare_box(b, ctx.light, cam));
  for (const CylinderObject& c : spec.cylinders)
    ctx.cylinders.push_back(prepare_cylinder(c, ctx.light, cam));
  ctx.half_diag = 0.5 * std::hypot(cam.width, cam.height);

  const bool distorted = cv::norm(cam.distortion) > 0;
  // Each output pixel averages ss x ss rays on a regular grid: the box filter of cv::resize with
  // INTER_AREA for an integer factor, without the supersampled buffer.
  cv::Mat img(cam.height, cam.width, CV_32FC3);
  const float inv_n = 1.0f / float(ss * ss);
  cv::parallel_for_(
      cv::Range(0, img.rows),
      [&](const cv::Range& range) {
        for (int r = range.start; r < range.end; ++r) {
          cv::Vec3f* row = img.ptr<cv::Vec3f>(r);
          // Warm start of the undistortion, per sub-pixel row; rows never share it, so the
          // result does not depend on how rows are split between threads.
          std::vector<cv::Point2d> last(ss, cv::Point2d(kInf, kInf));
          for (int col = 0; col < img.cols; ++col) {
            cv::Vec3f sum(0, 0, 0);
            for (int sy = 0; sy < ss; ++sy) {
              const double v = r - 0.5 + (sy + 0.5) / ss;
              for (int sx = 0; sx < ss; ++sx) {
                const double u = col - 0.5 + (sx + 0.5) / ss;
                double x = (u - cam.cx) / cam.fx, y = (v - cam.cy) / cam.fy;
                if (distorted) {
                  const cv::Point2d guess = last[sy].x == kInf ? cv::Point2d(x, y) : last[sy];
                  last[sy] = undistort_normalized(cam.distortion, x, y, guess);
                  x = last[sy].x;
                  y = last[sy].y;
                }
                const cv::Vec3d d = ctx.world_from_cam * cv::Vec3d(x, y, 1.0);
                const int set = int(hash2(col * ss + sx, r * ss + sy, 99) & 3u);
                sum += shade(ctx, d, u, v, x * cam.fx + cam.cx, y * cam.fy + cam.cy, set);
              }
            }
            row[col] = sum * inv_n;
          }
        }
      },
      std::max(1, img.rows / 8));

  if (spec.blur_sigma_px > 0) cv::GaussianBlur(img, img, cv::Size(), spec.blur_sigma_px);
  if (spec.noise_sigma > 0) {
    cv::Mat noise(img.size(), CV_32FC3);
    cv::RNG rng(spec.noise_seed * 0x9E3779B97F4A7C15ull + 1);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, spec.noise_sigma);
    img += noise;
  }
  RenderedScene out;
  img.convertTo(out.bgr, CV_8UC3);
  if (spec.jpeg_quality > 0) {
    media::encode_image(".jpg", out.bgr, out.jpeg,
                        {cv::IMWRITE_JPEG_QUALITY, std::clamp(spec.jpeg_quality, 1, 100)});
    out.bgr = media::decode_image(out.jpeg, cv::IMREAD_COLOR);
  }
  out.truth = compute_truth(spec);
  return out;
}

}  // namespace camruler::synth
