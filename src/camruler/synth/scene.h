// Synthetic scenes with exact ground truth: a pinhole camera (optionally with lens distortion)
// looking at a textured table plane with a reference sheet, flat objects and boxes on it.
//
// World frame: the table is the plane z = 0, z points up (towards the camera), units mm.
// The sheet frame: origin at sheet corner 0, x along the sheet's short side (0..short_mm),
// y along its long side (0..long_mm), on z = 0. Sheet corners are numbered 0:(0,0) 1:(short,0)
// 2:(short,long) 3:(0,long) in the sheet frame.
//
//   auto spec = camruler::synth::random_scene(camruler::synth::RandomSceneOptions{}, 42);
//   camruler::synth::RenderedScene scene = camruler::synth::render_scene(spec);
//   // scene.bgr is the photo, scene.truth what a perfect measurement would report.
//
// Designed for extension: stereo scenes render the same SceneSpec from two cameras; work-plane
// scenes replace the sheet texture with a checkerboard (SheetPlacement::pattern).
#pragma once

#include "camruler/core/reference_spec.h"
#include "camruler/core/rigid3d.h"
#include "camruler/core/shape_metrics.h"

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace camruler::synth {

// Pinhole camera. cam_from_world maps world points (mm) into the camera frame (x right, y down,
// z forward). distortion: OpenCV order k1 k2 p1 p2 k3 (zeros: none).
struct PinholeCamera {
  int width = 1600;
  int height = 1200;
  double fx = 1400, fy = 1400, cx = 800, cy = 600;
  cv::Vec<double, 5> distortion{0, 0, 0, 0, 0};
  Rigid3d cam_from_world{cv::Matx33d::eye(), {0, 0, 500}};

  cv::Matx33d intrinsics() const { return {fx, 0, cx, 0, fy, cy, 0, 0, 1}; }
  // Projects a world point to distorted pixel coordinates; nullopt if behind the camera.
  std::optional<cv::Point2d> project(const cv::Point3d& point_in_world) const;
  cv::Point3d center_in_world() const;
};

// Places the camera at `eye_in_world` looking at `target_in_world`, rolled by roll_rad about the
// optical axis.
PinholeCamera look_at(const cv::Point3d& eye_in_world, const cv::Point3d& target_in_world,
                      double roll_rad, double f_px, int width, int height);

enum class Lighting { kControlled, kDaylight, kDim, kFlash, kMixed };
const char* lighting_name(Lighting lighting);
std::optional<Lighting> parse_lighting(const std::string& name);
inline constexpr Lighting kAllLightings[] = {Lighting::kControlled, Lighting::kDaylight,
                                             Lighting::kDim, Lighting::kFlash, Lighting::kMixed};

enum class SheetPattern { kPlainPaper, kCheckerboard };

// The table around the sheet. kAuto: wood or cloth (or, with SceneSpec::light_table, a light
// table), drawn from the texture seed; the others are forced.
enum class TableSurface { kAuto, kWood, kCloth, kLight, kWhiteDesk, kBeige, kSpeckledStone };
const char* table_surface_name(TableSurface surface);
std::optional<TableSurface> parse_table_surface(const std::string& name);

// A reference on the table: its world pose (corner 0 position, direction of its x axis).
struct SheetPlacement {
  ReferenceSpec spec;  // rectangle or disc (disc: corner_in_world is its centre)
  cv::Point2d corner_in_world{0, 0};
  double yaw_rad = 0;  // angle of the sheet's x axis from the world x axis
  SheetPattern pattern = SheetPattern::kPlainPaper;
  // Checkerboard squares when pattern is kCheckerboard: centred on the sheet, square (i, j)
  // (i along the sheet's x) black when i + j is even, white paper around.
  int board_cols = 9, board_rows = 7;
  double square_mm = 25;
  cv::Vec3d paper_bgr{235, 238, 240};  // 0..255 albedo

  cv::Point2d world_from_sheet(const cv::Point2d& point_in_sheet) const;
  cv::Point2d sheet_from_world(const cv::Point2d& point_in_world) const;
};

// A flat object (card, coin, washer, paper cut-out) lying on the table: a polygon in world mm,
// thickness_mm above the plane (its top face is what the camera sees).
// A region printed on a flat object's top face (an ID card's band, name strip or photo).
struct ColourPatch {
  std::vector<cv::Point2d> outline_in_world;
  cv::Vec3d bgr{255, 255, 255};
};

struct FlatObject {
  std::string kind;  // "rectangle", "disc", "ellipse", "triangle", "polygon", "card", "note", ...
  std::vector<cv::Point2d> outline_in_world;
  double thickness_mm = 0.3;
  cv::Vec3d bgr{40, 40, 40};
  std::vector<ColourPatch> patches;  // printed on top, later ones over earlier ones
};

// A box standing on the table: footprint length x width centred at center_in_world, rotated
// by yaw_rad, height_mm tall.
struct BoxObject {
  std::string kind = "box";
  cv::Point2d center_in_world{0, 0};
  double yaw_rad = 0;
  double length_mm = 60, width_mm = 40, height_mm = 30;
  cv::Vec3d bgr{60, 90, 160};
};

// The box's footprint corners on the table, counter-clockwise (world mm).
std::vector<cv::Point2d> box_footprint_in_world(const BoxObject& box);

// A cylinder on the table: standing on one end (a can: footprint a disc of diameter_mm,
// length_mm tall) or lying on its side (a battery, a bottle: footprint length_mm x diameter_mm
// along yaw_rad, diameter_mm tall).
struct CylinderObject {
  cv::Point2d center_in_world{0, 0};  // centre of the footprint
  double yaw_rad = 0;                 // lying: direction of the axis
  double diameter_mm = 30, length_mm = 60;
  bool lying = false;
  cv::Vec3d bgr{60, 60, 150};
  std::string kind() const { return lying ? "cylinder_lying" : "cylinder_standing"; }
  double height_mm() const { return lying ? diameter_mm : length_mm; }
};

// The cylinder's footprint on the table (a 180-gon or a rectangle), counter-clockwise.
std::vector<cv::Point2d> cylinder_footprint_in_world(const CylinderObject& cylinder);

// The box that holds the cylinder (its bounds and the reach of its shadow).
BoxObject cylinder_bounding_box(const CylinderObject& cylinder);

struct SceneSpec {
  PinholeCamera camera;
  std::vector<SheetPlacement> sheets;  // usually one; zero or two for bad-input tests
  std::vector<FlatObject> flat_objects;
  std::vector<BoxObject> boxes;
  std::vector<CylinderObject> cylinders;
  Lighting lighting = Lighting::kControlled;
  bool light_table = false;  // with TableSurface::kAuto: table nearly as bright as the paper
  TableSurface table = TableSurface::kAuto;
  cv::Vec3d light_tint{1, 1, 1};  // coloured light: BGR gains on top of the lighting's own tint
  // A glare spot (a lamp's reflection) for any lighting: added light, Gaussian in the image.
  cv::Point2d glare_center_px{0, 0};
  double glare_sigma_px = 1, glare_level = 0;  // 0..255 added at the centre; 0: none
  bool flat_shadows = false;   // flat objects cast shadows (a thin dark line along their edge)
  uint64_t texture_seed = 1;   // table wood/cloth texture
  double noise_sigma = 2.0;    // sensor noise, 0..255 levels
  double blur_sigma_px = 0.6;  // optics blur
  int jpeg_quality = 92;       // 0: no JPEG round trip
  int supersample = 2;         // anti-aliasing: rays per pixel along each axis
  cv::Vec3d light_dir_in_world{0.3, -0.2, 1.0};  // towards the main light (shadows of boxes)
  uint64_t lighting_seed = 1;  // gradient directions, flash hot-spot position and size
  uint64_t noise_seed = 1;     // sensor noise pattern
};

struct RandomSceneOptions {
  int width = 1600, height = 1200;
  double min_tilt_deg = 0, max_tilt_deg = 10;  // camera axis from straight down
  std::optional<Lighting> lighting;            // nullopt: drawn at random
  ReferenceSpec reference;                     // default a4
  int min_flat_objects = 2, max_flat_objects = 5;
  int max_boxes = 0;
  bool allow_overhang = false;  // objects crossing the sheet's edge
  bool allow_distortion = false;
  bool allow_light_table = false;
};

// A random but valid scene: the whole sheet in view with a margin, objects not overlapping.
SceneSpec random_scene(const RandomSceneOptions& options, uint64_t seed);

// The table surface a scene is rendered with (kAuto resolved as the renderer resolves it).
TableSurface resolved_table_surface(const SceneSpec& spec);

struct ObjectTruth {
  std::string kind;
  ShapeMetrics metrics;         // footprint metrics in the sheet frame (mm)
  double height_mm = 0;         // 0 for flat objects
  cv::Point2d center_in_image;  // projection of the footprint centroid at z = 0 (px)
  cv::Point2d center_in_sheet;  // footprint centroid in the sheet frame (mm)
  bool overhangs_sheet = false;
  bool fully_visible = true;  // whole object inside the image (occlusion is not considered)
  cv::Rect2d bbox_in_image;   // bounding box of the projected object (top and bottom of boxes)
  // Outline of the object in the image: convex hull of its projected top and bottom (px).
  std::vector<cv::Point2d> silhouette_in_image;
};

struct SceneTruth {
  // Per sheet, corners 0..3 in distorted pixels. A disc has no corners: its rim points on the
  // sheet frame's +x, +y, -x, -y axes stand in.
  std::vector<std::array<cv::Point2d, 4>> sheet_corners_in_image;
  std::vector<ObjectTruth> objects;
  double tilt_deg = 0;  // camera axis from straight down
  std::string lighting;
  std::string table;  // table surface (table_surface_name)
  cv::Matx33d intrinsics;
  cv::Size image_size;
  cv::Vec<double, 5> distortion{0, 0, 0, 0, 0};  // OpenCV order k1 k2 p1 p2 k3
  Rigid3d cam_from_world;
};

struct RenderedScene {
  cv::Mat bgr;  // CV_8UC3
  SceneTruth truth;
  // The JPEG file whose decoding is exactly `bgr` (empty when spec.jpeg_quality is 0), so that a
  // written file and the in-memory image agree pixel for pixel.
  std::vector<uint8_t> jpeg;
};

// Renders the photo and its truth. Any camera works (stereo: the same spec with another camera).
RenderedScene render_scene(const SceneSpec& spec);

// The ground truth alone (no rendering), e.g. for a second camera of a stereo pair.
// Object metrics are in the frame of sheets[0] (world frame when there is no sheet).
SceneTruth compute_truth(const SceneSpec& spec);

// Tilt of the camera's optical axis from straight down (world -z), degrees.
double camera_tilt_deg(const PinholeCamera& camera);

}  // namespace camruler::synth
