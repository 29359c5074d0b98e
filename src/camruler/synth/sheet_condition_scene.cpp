#include "camruler/synth/sheet_condition_scene.h"

#include "camruler/synth/scene_draw.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace camruler::synth {
namespace {

// A sheet side in the sheet frame: from corner k to corner k + 1, with its inward normal.
struct SheetSide {
  cv::Point2d from, to, along, inward;
  double length = 0;
};

std::array<cv::Point2d, 4> sheet_corners(const SheetPlacement& sheet) {
  const double w = sheet.spec.short_mm, l = sheet.spec.long_mm;
  return {cv::Point2d(0, 0), cv::Point2d(w, 0), cv::Point2d(w, l), cv::Point2d(0, l)};
}

SheetSide sheet_side(const SheetPlacement& sheet, int k) {
  const auto c = sheet_corners(sheet);
  SheetSide s;
  s.from = c[k];
  s.to = c[(k + 1) % 4];
  s.length = cv::norm(s.to - s.from);
  s.along = (s.to - s.from) / s.length;
  const cv::Point2d centre(sheet.spec.short_mm / 2, sheet.spec.long_mm / 2);
  s.inward = cv::Point2d(-s.along.y, s.along.x);
  if (s.inward.dot(centre - s.from) < 0) s.inward = -s.inward;
  return s;
}

// A direction in the sheet frame as a world direction (the sheet frame is rotated by its yaw).
cv::Point2d world_direction(const SheetPlacement& sheet, const cv::Point2d& d) {
  return sheet.world_from_sheet(d) - sheet.world_from_sheet({0, 0});
}

double yaw_of(const SheetPlacement& sheet, const cv::Point2d& d_in_sheet) {
  const cv::Point2d w = world_direction(sheet, d_in_sheet);
  return std::atan2(w.y, w.x);
}

// A rectangle of l x w mm (l along `along`) centred at `centre`, in the sheet frame, to world.
Poly world_rectangle(const SheetPlacement& sheet, const cv::Point2d& centre,
                     const cv::Point2d& along, double l, double w) {
  const cv::Point2d across(-along.y, along.x);
  Poly out;
  for (const auto& [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})
    out.push_back(sheet.world_from_sheet(centre + along * (a * l / 2) + across * (b * w / 2)));
  return out;
}

void shadow_over_side(Draw& draw, SceneSpec& scene) {
  if (scene.lighting == Lighting::kFlash) scene.lighting = Lighting::kDaylight;  // no shadows
  const SheetPlacement& sheet = scene.sheets.front();
  const int k = draw.integer(0, 3);
  const SheetSide side = sheet_side(sheet, k);
  BoxObject box;
  box.length_mm = draw.uniform(0.35, 0.6) * side.length;
  box.width_mm = draw.uniform(30, 55);
  box.height_mm = draw.uniform(70, 140);
  box.bgr = object_colour(draw);
  const double gap = draw.uniform(10, 35);  // from the side to the box
  const double t = side.length / 2 + draw.uniform(-0.15, 0.15) * side.length;
  const cv::Point2d centre = side.from + side.along * t + side.inward * (gap + box.width_mm / 2);
  box.center_in_world = sheet.world_from_sheet(centre);
  box.yaw_rad = yaw_of(sheet, side.along);
  scene.boxes.push_back(box);
  // The light stands over the sheet beyond the box, so the shadow falls outwards across the side
  // and some way onto the table.
  const double reach = gap + draw.uniform(20, 60);
  const double turn = draw.uniform(-0.4, 0.4);
  const cv::Point2d towards_light = side.inward * std::cos(turn) + side.along * std::sin(turn);
  const cv::Point2d horizontal = world_direction(sheet, towards_light) * (reach / box.height_mm);
  scene.light_dir_in_world = {horizontal.x, horizontal.y, 1.0};
  if (draw.chance(0.5)) {
    // A card across another side, as users leave them.
    const SheetSide other = sheet_side(sheet, (k + draw.integer(1, 3)) % 4);
    FlatObject card;
    card.kind = "card";
    const double tc = draw.uniform(0.25, 0.75) * other.length;
    const cv::Point2d c = other.from + other.along * tc + other.inward * draw.uniform(-10, 15);
    card.outline_in_world = world_rectangle(sheet, c, other.along, 85.6, 54.0);
    card.bgr = object_colour(draw);
    card.thickness_mm = 0.8;
    scene.flat_objects.push_back(card);
  }
}

void tall_objects_over_corners(Draw& draw, SceneSpec& scene) {
  const SheetPlacement& sheet = scene.sheets.front();
  const cv::Point3d eye = scene.camera.center_in_world();
  const cv::Point2d ground = sheet.sheet_from_world({eye.x, eye.y});
  const auto corners = sheet_corners(sheet);
  // The side whose corners lie farthest from the camera: cans in front of them hide them.
  int far_side = 0;
  double farthest = -1;
  for (int k = 0; k < 4; ++k) {
    const double d = cv::norm(corners[k] - ground) + cv::norm(corners[(k + 1) % 4] - ground);
    if (d > farthest) farthest = d, far_side = k;
  }
  // Each can stands between its corner and the camera, so that its body hides the corner, and
  // a little towards the other corner, over the far side.
  const SheetSide far = sheet_side(sheet, far_side);
  for (const int end : {0, 1}) {
    const cv::Point2d corner = end == 0 ? far.from : far.to;
    const cv::Point2d towards_other = end == 0 ? far.along : -far.along;
    const cv::Point2d to_camera = (ground - corner) / std::max(cv::norm(ground - corner), 1.0);
    CylinderObject can;
    can.diameter_mm = draw.uniform(55, 80);
    can.length_mm = draw.uniform(150, 260);
    can.bgr = object_colour(draw);
    const cv::Point2d centre = corner + to_camera * (can.diameter_mm / 2 + draw.uniform(0, 20)) +
                               towards_other * draw.uniform(0, 25);
    can.center_in_world = sheet.world_from_sheet(centre);
    scene.cylinders.push_back(can);
  }
}

void object_over_corner_and_side(Draw& draw, SceneSpec& scene) {
  const SheetPlacement& sheet = scene.sheets.front();
  const int k = draw.integer(0, 3);
  const SheetSide side = sheet_side(sheet, k);
  // Past the corner, along the side (covering 60-85 % of it), and over the side onto the table.
  const double past_corner = draw.uniform(10, 25);
  const double covered = draw.uniform(0.6, 0.85) * side.length;
  const double overhang = draw.uniform(10, 30);
  const double width = draw.uniform(50, 90);
  const double length = past_corner + covered;
  const cv::Point2d centre =
      side.from + side.along * (length / 2 - past_corner) + side.inward * (width / 2 - overhang);
  FlatObject cover;
  cover.kind = "rectangle";
  cover.outline_in_world = world_rectangle(sheet, centre, side.along, length, width);
  cover.bgr = object_colour(draw);
  cover.thickness_mm = draw.uniform(0.5, 3.0);
  scene.flat_objects.push_back(cover);
}

void high_iso_grain(Draw& draw, SceneSpec& scene) {
  if (draw.chance(0.6)) scene.lighting = Lighting::kDim;
  scene.noise_sigma = draw.uniform(10, 18);
  scene.jpeg_quality = 85;
}

void draw_table(Draw& draw, SceneSpec& scene) {
  static const TableSurface kTables[] = {TableSurface::kWood,  TableSurface::kCloth,
                                         TableSurface::kLight, TableSurface::kWhiteDesk,
                                         TableSurface::kBeige, TableSurface::kSpeckledStone};
  scene.table = kTables[draw.integer(0, 5)];
}

}  // namespace

const char* sheet_condition_name(SheetCondition condition) {
  switch (condition) {
    case SheetCondition::kShadowOverSide:
      return "shadow-over-side";
    case SheetCondition::kTallObjectsOverCorners:
      return "tall-objects-over-corners";
    case SheetCondition::kObjectOverCornerAndSide:
      return "object-over-corner-and-side";
    case SheetCondition::kHighIsoGrain:
      break;
  }
  return "high-iso-grain";
}

SceneSpec sheet_condition_scene(SheetCondition condition, const RandomSceneOptions& options,
                                uint64_t seed) {
  RandomSceneOptions base = options;
  if (condition != SheetCondition::kHighIsoGrain) {
    // The condition's own items only, so that nothing else decides whether the sheet is found.
    base.min_flat_objects = base.max_flat_objects = 0;
    base.max_boxes = 0;
    base.allow_overhang = false;
  }
  SceneSpec scene = random_scene(base, seed);
  const ReferenceSpec& ref = scene.sheets.front().spec;
  if (ref.is_disc()) return scene;
  Draw draw(seed ^ 0x53484545ull);  // a second stream: the first one placed camera and sheet
  draw_table(draw, scene);
  switch (condition) {
    case SheetCondition::kShadowOverSide:
      shadow_over_side(draw, scene);
      break;
    case SheetCondition::kTallObjectsOverCorners:
      tall_objects_over_corners(draw, scene);
      break;
    case SheetCondition::kObjectOverCornerAndSide:
      object_over_corner_and_side(draw, scene);
      break;
    case SheetCondition::kHighIsoGrain:
      high_iso_grain(draw, scene);
      break;
  }
  return scene;
}

SceneSpec sheet_condition_scene(const RandomSceneOptions& options, uint64_t seed) {
  return sheet_condition_scene(SheetCondition(seed % kSheetConditionCount), options, seed);
}

}  // namespace camruler::synth
