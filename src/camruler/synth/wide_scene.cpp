#include "camruler/synth/wide_scene.h"

#include "camruler/synth/scene_draw.h"
#include "camruler/synth/sheet_condition_scene.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <optional>

namespace camruler::synth {
namespace {

constexpr double kIdWidthMm = 85.6, kIdHeightMm = 53.98, kIdCornerMm = 3.18;
constexpr double kGapMm = 5.0;         // between placed items
constexpr double kEdgeMarginMm = 6.0;  // items inside keep off the sheet's edge
constexpr double kCornerClearMm = 20.0;

enum class Item {
  kIdCard,
  kPaleCard,
  kStickyNote,
  kBox,
  kStandingCylinder,
  kLyingCylinder,
  kTouchingPair,
  kSimilarCoins,
  kAcrossEdge,
  kAcrossCorner,
};
constexpr int kItemCount = 10;

enum class Where { kInside, kAcrossEdge, kOverCorner };

Poly rectangle(double l, double w) {
  return {{-l / 2, -w / 2}, {l / 2, -w / 2}, {l / 2, w / 2}, {-l / 2, w / 2}};
}

// A rectangle with quarter-circle corners of radius r, counter-clockwise.
Poly rounded_rectangle(double l, double w, double r) {
  Poly p;
  const cv::Point2d centers[4] = {{l / 2 - r, -w / 2 + r},
                                  {l / 2 - r, w / 2 - r},
                                  {-l / 2 + r, w / 2 - r},
                                  {-l / 2 + r, -w / 2 + r}};
  for (int k = 0; k < 4; ++k)
    for (int i = 0; i <= 8; ++i) {
      const double t = (k - 1) * CV_PI / 2 + i * CV_PI / 16;
      p.emplace_back(centers[k].x + r * std::cos(t), centers[k].y + r * std::sin(t));
    }
  return p;
}

Poly hull_of(const Poly& a, const Poly& b) {
  std::vector<cv::Point2f> pts;
  for (const Poly* p : {&a, &b})
    for (const auto& q : *p) pts.emplace_back(float(q.x), float(q.y));
  std::vector<cv::Point2f> hull;
  cv::convexHull(pts, hull, false, true);
  Poly out(hull.begin(), hull.end());
  if (cv::contourArea(hull, true) < 0) std::reverse(out.begin(), out.end());
  return out;
}

cv::Vec3d clamp_bgr(const cv::Vec3d& v) {
  return {std::clamp(v[0], 0.0, 255.0), std::clamp(v[1], 0.0, 255.0), std::clamp(v[2], 0.0, 255.0)};
}

// Places items on the sheet, in the sheet frame, keeping them apart.
class Placer {
 public:
  Placer(Draw& draw, double sw, double sl) : draw_(draw), sw_(sw), sl_(sl) {}

  // A pose (centre, angle) for `local` (centred on the origin), or false after 300 tries.
  bool place(const Poly& local, Where where, cv::Point2d& center, double& angle) {
    double r = 0;
    for (const auto& q : local) r = std::max(r, cv::norm(q));
    for (int attempt = 0; attempt < 300; ++attempt) {
      angle = draw_.uniform(0, 2 * CV_PI);
      if (!draw_center(where, r, center)) continue;
      const Poly outline = transform(local, angle, center);
      if (!fits(outline, where)) continue;
      bool apart = true;
      for (const Poly& p : placed_) apart = apart && separation(outline, p) >= kGapMm;
      if (!apart) continue;
      placed_.push_back(outline);
      return true;
    }
    return false;
  }

 private:
  bool draw_center(Where where, double r, cv::Point2d& c) {
    switch (where) {
      case Where::kInside:
        if (sw_ < 2 * (r + kEdgeMarginMm) || sl_ < 2 * (r + kEdgeMarginMm)) return false;
        c = {draw_.uniform(r + kEdgeMarginMm, sw_ - r - kEdgeMarginMm),
             draw_.uniform(r + kEdgeMarginMm, sl_ - r - kEdgeMarginMm)};
        return true;
      case Where::kAcrossEdge: {
        const int edge = draw_.integer(0, 3);
        const double len = edge % 2 == 0 ? sw_ : sl_;
        if (len < 2 * (kCornerClearMm + r)) return false;
        const double t = draw_.uniform(kCornerClearMm + r, len - kCornerClearMm - r);
        const double inward = draw_.uniform(-0.3, 0.4) * r;
        const cv::Point2d by_edge[4] = {
            {t, inward}, {sw_ - inward, t}, {t, sl_ - inward}, {inward, t}};
        c = by_edge[edge];
        return true;
      }
      case Where::kOverCorner: {
        const cv::Point2d corners[4] = {{0, 0}, {sw_, 0}, {sw_, sl_}, {0, sl_}};
        const int k = draw_.integer(0, 3);
        const cv::Point2d inward(k == 0 || k == 3 ? 1 : -1, k < 2 ? 1 : -1);
        const double dx = draw_.uniform(-0.2, 0.35) * r, dy = draw_.uniform(-0.2, 0.35) * r;
        c = corners[k] + cv::Point2d(inward.x * dx, inward.y * dy);
        return true;
      }
    }
    return false;
  }

  bool fits(const Poly& outline, Where where) const {
    int inside = 0, outside = 0;
    for (const auto& q : outline) {
      const bool in = q.x >= kEdgeMarginMm && q.y >= kEdgeMarginMm && q.x <= sw_ - kEdgeMarginMm &&
                      q.y <= sl_ - kEdgeMarginMm;
      inside += in;
      outside += q.x < -3 || q.y < -3 || q.x > sw_ + 3 || q.y > sl_ + 3;
    }
    if (where == Where::kInside) return inside == int(outline.size());
    if (inside == 0 || outside == 0) return false;
    if (where == Where::kAcrossEdge) return true;
    // Over a corner: the corner itself is hidden.
    std::vector<cv::Point2f> o(outline.begin(), outline.end());
    for (const cv::Point2f c : {cv::Point2f(0, 0), cv::Point2f(float(sw_), 0),
                                cv::Point2f(float(sw_), float(sl_)), cv::Point2f(0, float(sl_))})
      if (cv::pointPolygonTest(o, c, false) > 0) return true;
    return false;
  }

  Draw& draw_;
  double sw_, sl_;
  std::vector<Poly> placed_;
};

// Builds the scene's objects from items; outlines in the sheet frame become world outlines.
class ItemBuilder {
 public:
  ItemBuilder(Draw& draw, SceneSpec& scene)
      : draw_(draw),
        scene_(scene),
        sheet_(scene.sheets.front()),
        placer_(draw, sheet_.spec.short_mm, sheet_.spec.long_mm) {}

  void add(Item item) {
    switch (item) {
      case Item::kIdCard:
        return id_card();
      case Item::kPaleCard: {
        const cv::Vec3d bgr = pale_white();
        const double thickness = draw_.uniform(0.3, 0.8);
        flat("card", rounded_rectangle(kIdWidthMm, kIdHeightMm, kIdCornerMm), bgr, Where::kInside,
             thickness);
        return;
      }
      case Item::kStickyNote: {
        static const cv::Vec3d kNotes[] = {{140, 232, 250}, {205, 195, 252}, {185, 245, 205}};
        const double side = draw_.chance(0.5) ? 76 : 51;
        const cv::Vec3d bgr = kNotes[draw_.integer(0, 2)];
        const double thickness = draw_.uniform(0.2, 0.5);
        flat("note", rectangle(76, side), bgr, Where::kInside, thickness);
        return;
      }
      case Item::kBox:
        return box();
      case Item::kStandingCylinder:
      case Item::kLyingCylinder:
        return cylinder(item == Item::kLyingCylinder);
      case Item::kTouchingPair:
        return touching_pair();
      case Item::kSimilarCoins:
        return coins();
      case Item::kAcrossEdge:
      case Item::kAcrossCorner: {
        const double l = draw_.uniform(45, 100), w = draw_.uniform(25, std::min(l, 65.0));
        const cv::Vec3d bgr = object_colour(draw_);
        const double thickness = draw_.uniform(0.3, 0.8);
        flat("rectangle", rectangle(l, w), bgr,
             item == Item::kAcrossEdge ? Where::kAcrossEdge : Where::kOverCorner, thickness);
        return;
      }
    }
  }

  // For solid scenes: a box (0), a standing (1) or a lying cylinder (2) of any size.
  void add_solid(int which) {
    if (which == 0) return box(true);
    cylinder(which == 2, true);
  }

 private:
  Poly to_world(const Poly& local, double angle, const cv::Point2d& center) const {
    Poly out;
    for (const auto& q : transform(local, angle, center)) out.push_back(sheet_.world_from_sheet(q));
    return out;
  }

  cv::Vec3d pale_white() {
    const cv::Vec3d paper = sheet_.paper_bgr;
    const double gain = draw_.uniform(0.97, 1.07);
    const cv::Vec3d shift{draw_.uniform(-4, 4), draw_.uniform(-4, 4), draw_.uniform(-4, 4)};
    return clamp_bgr(paper * gain + shift);
  }

  FlatObject* flat(const std::string& kind, const Poly& local, const cv::Vec3d& bgr, Where where,
                   double thickness) {
    cv::Point2d c;
    double angle;
    if (!placer_.place(local, where, c, angle)) return nullptr;
    FlatObject f;
    f.kind = kind;
    f.outline_in_world = to_world(local, angle, c);
    f.thickness_mm = thickness;
    f.bgr = bgr;
    scene_.flat_objects.push_back(f);
    last_angle_ = angle;
    last_center_ = c;
    return &scene_.flat_objects.back();
  }

  // An ID-1 card: white or pale base, a coloured band along one long edge, a white name strip
  // and a photo block.
  void id_card() {
    static const cv::Vec3d kBands[] = {{30, 200, 240}, {160, 90, 30}, {60, 150, 40}, {50, 50, 190}};
    const cv::Vec3d base = draw_.chance(0.5) ? pale_white() : cv::Vec3d(215, 225, 235);
    FlatObject* card = flat("card", rounded_rectangle(kIdWidthMm, kIdHeightMm, kIdCornerMm), base,
                            Where::kInside, 0.76);
    if (!card) return;
    const double hx = kIdWidthMm / 2, hy = kIdHeightMm / 2;
    const auto patch = [&](double x0, double y0, double x1, double y1, const cv::Vec3d& bgr) {
      const Poly local = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
      card->patches.push_back({to_world(local, last_angle_, last_center_), bgr});
    };
    const cv::Vec3d band = kBands[draw_.integer(0, 3)];
    patch(-hx + 1.0, hy - 13, hx - 1.0, hy - 1.0, band);  // band
    patch(-12, -7, hx - 5, 5, cv::Vec3d(250, 252, 252));  // name strip
    const cv::Vec3d face{draw_.uniform(70, 120), draw_.uniform(100, 140), draw_.uniform(140, 190)};
    patch(-hx + 5, -hy + 5, -16, 8, face);
  }

  cv::Vec3d box_colour() {
    if (draw_.chance(0.5)) return cv::Vec3d(70, 115, 160) * draw_.uniform(0.7, 1.0);  // cardboard
    return object_colour(draw_);
  }

  // A box of the wide scenes' sizes, or (`solid_sizes`) of every size a box on an A4 sheet has:
  // a matchbox to a shoe box, a card-thin lid to a tall carton.
  void box(bool solid_sizes = false) {
    const double l = solid_sizes ? draw_.uniform(25, 150) : draw_.uniform(35, 100);
    const double w = solid_sizes ? draw_.uniform(20, std::min(l, 100.0)) : draw_.uniform(25, l);
    const double h = solid_sizes ? draw_.uniform(5, 120) : draw_.uniform(10, 60);
    cv::Point2d c;
    double angle;
    if (!placer_.place(rectangle(l, w), Where::kInside, c, angle)) return;
    BoxObject b;
    b.center_in_world = sheet_.world_from_sheet(c);
    b.yaw_rad = angle + sheet_.yaw_rad;
    b.length_mm = l, b.width_mm = w, b.height_mm = h;
    b.bgr = box_colour();
    scene_.boxes.push_back(b);
  }

  // A cylinder of the wide scenes' sizes, or (`solid_sizes`) from a pen to a roll lying, from a
  // jar lid (about 1 cm tall) to a bottle standing.
  void cylinder(bool lying, bool solid_sizes = false) {
    CylinderObject cyl;
    cyl.lying = lying;
    if (solid_sizes) {
      cyl.diameter_mm = lying ? draw_.uniform(8, 70) : draw_.uniform(20, 125);
      cyl.length_mm = lying ? draw_.uniform(std::max(40.0, 1.5 * cyl.diameter_mm), 200)
                            : (draw_.chance(0.25) ? draw_.uniform(8, 20) : draw_.uniform(30, 180));
    } else {
      cyl.diameter_mm = lying ? draw_.uniform(10, 50) : draw_.uniform(30, 80);
      cyl.length_mm = lying ? draw_.uniform(std::max(40.0, 1.5 * cyl.diameter_mm), 160)
                            : draw_.uniform(40, 120);
    }
    const Poly local = lying ? rectangle(cyl.length_mm, cyl.diameter_mm)
                             : ellipse_outline(cyl.diameter_mm / 2, cyl.diameter_mm / 2, 90);
    cv::Point2d c;
    double angle;
    if (!placer_.place(local, Where::kInside, c, angle)) return;
    cyl.center_in_world = sheet_.world_from_sheet(c);
    cyl.yaw_rad = angle + sheet_.yaw_rad;
    cyl.bgr = box_colour();
    scene_.cylinders.push_back(cyl);
  }

  // Two flat rectangles of clearly different colour sharing part of an edge.
  void touching_pair() {
    const double la = draw_.uniform(35, 80), wa = draw_.uniform(25, 55);
    const double lb = draw_.uniform(35, 80), wb = draw_.uniform(25, 55);
    const double offset = draw_.uniform(-0.3, 0.3) * std::min(wa, wb);
    const Poly a = transform(rectangle(la, wa), 0, {-lb / 2, 0});
    const Poly b = transform(rectangle(lb, wb), 0, {la / 2, offset});
    cv::Point2d c;
    double angle;
    if (!placer_.place(hull_of(a, b), Where::kInside, c, angle)) return;
    const double hue = draw_.uniform(0, 360);
    const double thickness = draw_.uniform(0.3, 0.8);
    const double other_hue = hue + draw_.uniform(100, 260);
    for (const auto& [outline, h] : {std::pair{a, hue}, std::pair{b, other_hue}}) {
      FlatObject f;
      f.kind = "rectangle";
      f.outline_in_world = to_world(outline, angle, c);
      f.thickness_mm = thickness;
      const double saturation = draw_.uniform(0.6, 1.0), value = draw_.uniform(0.35, 0.75);
      f.bgr = hsv_to_bgr(h, saturation, value);
      scene_.flat_objects.push_back(f);
    }
  }

  // Two to four coins whose diameters lie within 7% of one another.
  void coins() {
    static const cv::Vec3d kMetals[] = {{60, 110, 180}, {165, 168, 170}, {70, 160, 200}};
    const double base = draw_.uniform(19, 27);
    const int n = draw_.integer(2, 4);
    for (int i = 0; i < n; ++i) {
      const double d = base * draw_.uniform(0.93, 1.07);
      const cv::Vec3d metal = kMetals[draw_.integer(0, 2)];
      const double shade = draw_.uniform(0.8, 1.1), thickness = draw_.uniform(1.5, 2.2);
      flat("disc", ellipse_outline(d / 2, d / 2, 360), clamp_bgr(metal * shade), Where::kInside,
           thickness);
    }
  }

  Draw& draw_;
  SceneSpec& scene_;
  const SheetPlacement& sheet_;
  Placer placer_;
  double last_angle_ = 0;
  cv::Point2d last_center_;
};

void draw_table_and_light(Draw& draw, SceneSpec& scene) {
  static const TableSurface kTables[] = {TableSurface::kWood,  TableSurface::kCloth,
                                         TableSurface::kLight, TableSurface::kWhiteDesk,
                                         TableSurface::kBeige, TableSurface::kSpeckledStone};
  scene.table = kTables[draw.integer(0, 5)];
  scene.flat_shadows = true;
  if (draw.chance(0.3)) {
    // A strong colour cast (BGR gains): orange lamp, blue shade, green or magenta fluorescent.
    static const cv::Vec3d kTints[] = {
        {0.6, 0.85, 1.25}, {1.3, 0.95, 0.7}, {0.85, 1.15, 0.8}, {1.15, 0.8, 1.15}};
    scene.light_tint = kTints[draw.integer(0, 3)];
  }
  if (draw.chance(0.25) && scene.lighting != Lighting::kFlash) {
    // A lamp's reflection somewhere on the sheet.
    const SheetPlacement& sheet = scene.sheets.front();
    const cv::Point2d on_sheet{draw.uniform(0.1, 0.9) * sheet.spec.short_mm,
                               draw.uniform(0.1, 0.9) * sheet.spec.long_mm};
    const cv::Point2d w = sheet.world_from_sheet(on_sheet);
    if (const auto p = scene.camera.project({w.x, w.y, 0})) {
      scene.glare_center_px = *p;
      scene.glare_sigma_px = draw.uniform(0.03, 0.09) * scene.camera.width;
      scene.glare_level = draw.uniform(60, 180);
    }
  }
}

}  // namespace

const char* scene_kind_name(SceneKind kind) {
  switch (kind) {
    case SceneKind::kWide:
      return "wide";
    case SceneKind::kSolid:
      return "solid";
    case SceneKind::kSheet:
      return "sheet";
    case SceneKind::kDefault:
      break;
  }
  return "default";
}

std::optional<SceneKind> parse_scene_kind(const std::string& name) {
  if (name == "default") return SceneKind::kDefault;
  if (name == "wide") return SceneKind::kWide;
  if (name == "solid") return SceneKind::kSolid;
  if (name == "sheet") return SceneKind::kSheet;
  return std::nullopt;
}

namespace {

// Camera, sheet and table of an ordinary scene with nothing on the sheet, for a scene kind that
// places its own items; empty when the sheet leaves no room for them (a disc or a small sheet).
std::optional<SceneSpec> bare_sheet_scene(const RandomSceneOptions& options, uint64_t seed) {
  RandomSceneOptions base = options;
  base.min_flat_objects = base.max_flat_objects = 0;
  base.max_boxes = 0;
  base.allow_overhang = false;
  base.allow_light_table = false;
  SceneSpec scene = random_scene(base, seed);
  const ReferenceSpec& ref = scene.sheets.front().spec;
  if (ref.is_disc() || ref.short_mm < 140) return std::nullopt;
  return scene;
}

}  // namespace

SceneSpec solid_scene(const RandomSceneOptions& options, uint64_t seed) {
  std::optional<SceneSpec> bare = bare_sheet_scene(options, seed);
  if (!bare) return random_scene(options, seed);  // no room on it
  SceneSpec scene = std::move(*bare);
  Draw draw(seed ^ 0x534f4c49ull);  // a second stream: the first one placed camera and sheet
  ItemBuilder builder(draw, scene);
  const int n = draw.integer(1, 3);
  for (int i = 0; i < n; ++i) builder.add_solid(draw.integer(0, 2));
  return scene;
}

SceneSpec wide_scene(const RandomSceneOptions& options, uint64_t seed) {
  std::optional<SceneSpec> bare = bare_sheet_scene(options, seed);
  if (!bare) return random_scene(options, seed);  // no room on it
  SceneSpec scene = std::move(*bare);
  Draw draw(seed ^ 0x57494445ull);  // a second stream: the first one placed camera and sheet
  draw_table_and_light(draw, scene);
  ItemBuilder builder(draw, scene);
  const int n = draw.integer(2, 4);
  for (int i = 0; i < n; ++i) builder.add(Item(draw.integer(0, kItemCount - 1)));
  return scene;
}

SceneSpec scene_of_kind(SceneKind kind, const RandomSceneOptions& options, uint64_t seed) {
  switch (kind) {
    case SceneKind::kWide:
      return wide_scene(options, seed);
    case SceneKind::kSolid:
      return solid_scene(options, seed);
    case SceneKind::kSheet:
      return sheet_condition_scene(options, seed);
    case SceneKind::kDefault:
      break;
  }
  return random_scene(options, seed);
}

}  // namespace camruler::synth
