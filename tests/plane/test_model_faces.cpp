// Top faces and sides from a two-class segmentation model's instances (plane/model_faces.h), on
// hand-made masks, and through locate_objects with masks from generated scenes' geometry.
#include "camruler/plane/locate.h"
#include "camruler/plane/model_faces.h"
#include "camruler/synth/workplane_scene.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <ostream>
#include <string>

namespace camruler::plane {
namespace {

// An instance whose mask is `r` (image pixels), in a roi grown by 3 px as the segmenter's are.
detect::SegmentedDetection instance(int class_id, const cv::Rect& r, float score = 0.9f) {
  detect::SegmentedDetection s;
  s.detection.box_in_image = cv::Rect2d(r);
  s.detection.class_id = class_id;
  s.detection.score = score;
  s.mask.roi_in_image = cv::Rect(r.x - 3, r.y - 3, r.width + 6, r.height + 6);
  s.mask.mask = cv::Mat::zeros(s.mask.roi_in_image.size(), CV_8U);
  s.mask.mask(cv::Rect(3, 3, r.width, r.height)).setTo(255);
  return s;
}

// The object's mask `m` (over its box) as a full image.
cv::Mat in_image(const cv::Mat& m, const cv::Rect& box, cv::Size size = {200, 200}) {
  cv::Mat full = cv::Mat::zeros(size, CV_8U);
  m.copyTo(full(box));
  return full;
}

cv::Mat rect_mask(const cv::Rect& r, cv::Size size = {200, 200}) {
  cv::Mat m = cv::Mat::zeros(size, CV_8U);
  m(r).setTo(255);
  return m;
}

TEST(ModelFaces, ClassesByNameOrByIdForTwoClassModels) {
  const ModelFacesOptions o;
  auto c = face_classes({"top", "sides"}, o);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->top, 0);
  EXPECT_EQ(c->side, 1);
  EXPECT_TRUE(c->by_name);
  c = face_classes({"Side", "box", "Top_Face"}, o);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->top, 2);
  EXPECT_EQ(c->side, 0);
  c = face_classes({"a", "b"}, o);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->top, 0);
  EXPECT_EQ(c->side, 1);
  EXPECT_FALSE(c->by_name);
  EXPECT_FALSE(face_classes({"person", "car", "truck"}, o));
  EXPECT_FALSE(face_classes({"top"}, o));
}

TEST(ModelFaces, EachSideGoesToTheTopItTouchesOrOverlapsMost) {
  // Object A: top (20, 20, 40, 20), a side just below it (touching, no overlap) and one to its
  // right overlapping it by 2 columns. Object B: top (120, 100, 30, 30), its side below reaching
  // up 5 rows into it. A stray side far from both tops.
  const cv::Rect top_a(20, 20, 40, 20), below_a(20, 40, 40, 15), right_a(58, 22, 10, 30);
  const cv::Rect top_b(120, 100, 30, 30), below_b(120, 125, 30, 20), stray(170, 10, 10, 10);
  const std::vector<detect::SegmentedDetection> instances = {
      instance(0, top_a, 0.8f), instance(1, below_a), instance(0, top_b, 0.7f),
      instance(1, right_a),     instance(1, below_b), instance(1, stray)};
  const ModelFacesReport r = pair_faces(instances, {0, 1, true}, {});
  ASSERT_EQ(r.objects.size(), 2u);
  EXPECT_EQ(r.unpaired_sides, 1);
  const ModelFaces& a = r.objects[0];
  EXPECT_EQ(a.side_instances, 2);
  EXPECT_FLOAT_EQ(a.score, 0.8f);
  EXPECT_EQ(a.box_in_image, top_a | below_a | right_a);
  EXPECT_EQ(cv::countNonZero(in_image(a.top_mask, a.box_in_image) ^ rect_mask(top_a)), 0);
  // The overlap stays with the top.
  const cv::Mat sides_a = (rect_mask(below_a) | rect_mask(right_a)) & ~rect_mask(top_a);
  EXPECT_EQ(cv::countNonZero(in_image(a.side_mask, a.box_in_image) ^ sides_a), 0);
  const ModelFaces& b = r.objects[1];
  EXPECT_EQ(b.side_instances, 1);
  EXPECT_EQ(cv::countNonZero(b.side_mask), 30 * 15);  // 20 rows minus the 5 under the top
}

TEST(ModelFaces, ASideBetweenTwoTopsGoesToTheOneItTouchesMore) {
  // The side touches top 1 along 30 columns and top 2 along 10 rows.
  const cv::Rect top1(10, 10, 30, 20), top2(45, 30, 20, 10), side(10, 31, 34, 10);
  const auto r =
      pair_faces({instance(0, top1), instance(0, top2), instance(1, side)}, {0, 1, true}, {});
  ASSERT_EQ(r.objects.size(), 2u);
  EXPECT_EQ(r.objects[0].side_instances, 1);
  EXPECT_EQ(r.objects[1].side_instances, 0);
  EXPECT_EQ(cv::countNonZero(r.objects[1].side_mask), 0);
}

TEST(ModelFaces, SpecksAreIgnored) {
  const auto r = pair_faces(
      {instance(0, {10, 10, 5, 5}), instance(0, {50, 50, 20, 20}), instance(1, {50, 70, 10, 2})},
      {0, 1, true}, {});
  ASSERT_EQ(r.objects.size(), 1u);  // the 25-px top is a speck, and so is the 20-px side
  EXPECT_EQ(r.objects[0].box_in_image, cv::Rect(50, 50, 20, 20));
  EXPECT_EQ(r.unpaired_sides, 0);
}

TEST(ModelFaces, EdgesComeFromTheModelsSplit) {
  // Top above its side ("up" is -y): E_u is the top's bottom row without the silhouette's
  // outline columns, E_l the outline more than 2 px below the top.
  const auto r =
      pair_faces({instance(0, {10, 10, 20, 10}), instance(1, {10, 20, 20, 10})}, {0, 1, true}, {});
  ASSERT_EQ(r.objects.size(), 1u);
  const FaceSegmentation f = face_segmentation_from_model(r.objects[0], {});
  EXPECT_TRUE(f.has_visible_side) << f.note;
  ASSERT_EQ(f.upper_edge.size(), 18u);
  for (const cv::Point2d& p : f.upper_edge) EXPECT_EQ(p.y, 19);
  ASSERT_FALSE(f.lower_edge.empty());
  for (const cv::Point2d& p : f.lower_edge) EXPECT_GE(p.y, 22);
  // Without a side: no visible side, said so.
  const auto alone = pair_faces({instance(0, {10, 10, 20, 10})}, {0, 1, true}, {});
  const FaceSegmentation g = face_segmentation_from_model(alone.objects[0], {});
  EXPECT_FALSE(g.has_visible_side);
  EXPECT_NE(g.note.find("no visible side"), std::string::npos);
}

TEST(ModelFaces, FoundObjectIsTheSilhouetteWithItsFlags) {
  PlaneCalibration cal;  // 1 mm per pixel, squares over (0, 0)-(100, 100)
  cal.image_size = {200, 200};
  cal.board_size_mm = {100, 100};
  const auto r = pair_faces({instance(0, {20, 20, 30, 20}), instance(1, {20, 40, 30, 10}),
                             instance(0, {90, 150, 20, 20}), instance(0, {0, 120, 20, 20})},
                            {0, 1, true}, {});
  ASSERT_EQ(r.objects.size(), 3u);
  const FoundObject inside = found_object_from_faces(r.objects[0], cal);
  EXPECT_EQ(inside.box_in_image, cv::Rect(20, 20, 30, 30));
  EXPECT_EQ(inside.area_px, 30 * 30);
  EXPECT_EQ(cv::boundingRect(inside.contour), cv::Rect(20, 20, 30, 30));
  EXPECT_FALSE(inside.touches_board_edge);
  EXPECT_FALSE(inside.touches_image_border);
  EXPECT_TRUE(found_object_from_faces(r.objects[1], cal).touches_board_edge);
  EXPECT_FALSE(found_object_from_faces(r.objects[1], cal).touches_image_border);
  EXPECT_TRUE(found_object_from_faces(r.objects[2], cal).touches_image_border);
}

// Generated boxes with their true top faces and sides as the instances of a perfect two-class
// model (projected box corners: the top face is the image of the top rectangle, the sides the
// rest of the hull), through locate_objects' model path.
struct TruthScene {
  synth::WorkplaneSceneSpec spec;
  synth::WorkplaneScene scene;
  PlaneCalibration cal;
  std::array<cv::Point2d, 4> grid_corners;
};

// Seeds 4, 6 and 9; CAMRULER_MODEL_FACES_SEEDS=N runs seeds 1..N instead (for wider figures).
std::vector<uint64_t> seeds() {
  if (const char* n = std::getenv("CAMRULER_MODEL_FACES_SEEDS")) {
    std::vector<uint64_t> all;
    for (uint64_t s = 1; s <= uint64_t(std::max(1, std::atoi(n))); ++s) all.push_back(s);
    return all;
  }
  return {4, 6, 9};
}

// Rendered once per seed for all the tests below.
const TruthScene& truth_scene(uint64_t seed) {
  static std::map<uint64_t, TruthScene> cache;
  if (auto it = cache.find(seed); it != cache.end()) return it->second;
  TruthScene& t = cache[seed];
  t.spec = synth::random_workplane_scene({}, seed);
  const auto empty = synth::render_workplane(t.spec, false);
  t.scene = synth::render_workplane(t.spec, true);
  BoardCalibrationOptions options;
  options.intrinsics = CameraIntrinsics{empty.intrinsics, {}, empty.bgr.size()};
  const BoardSpec board{t.spec.board_squares_x - 1, t.spec.board_squares_y - 1, t.spec.square_mm};
  auto report = calibrate_board(empty.bgr, board, options);
  EXPECT_TRUE(report.calibration) << report.reason;
  if (report.calibration) t.cal = *report.calibration;
  t.grid_corners = empty.grid_corners_in_image;
  return t;
}

// A model's boundary errors, in pixels: the top face grown (> 0) or shrunk (< 0) inside the
// silhouette, the silhouette grown or shrunk; and the mean errors allowed for them.
struct MaskError {
  int top_px = 0, silhouette_px = 0;
  double max_corrected_mm = 0, max_cuboid_mm = 0;
};
void PrintTo(const MaskError& e, std::ostream* os) {
  *os << "top " << e.top_px << " px, outline " << e.silhouette_px << " px, limits "
      << e.max_corrected_mm << " / " << e.max_cuboid_mm << " mm";
}

void grow(cv::Mat& mask, int px) {
  if (px == 0) return;
  const int k = 2 * std::abs(px) + 1;
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, {k, k});
  if (px > 0) cv::dilate(mask, mask, kernel);
  if (px < 0) cv::erode(mask, mask, kernel);
}

detect::SegmentedDetection polygon_instance(int class_id, const cv::Mat& mask) {
  detect::SegmentedDetection s;
  s.detection.class_id = class_id;
  s.detection.score = 0.9f;
  s.mask.roi_in_image = cv::boundingRect(mask);
  s.mask.mask = mask(s.mask.roi_in_image).clone();
  s.detection.box_in_image = cv::Rect2d(s.mask.roi_in_image);
  return s;
}

// A two-class model's instances from the boxes' geometry: the top face is the image of the top
// rectangle, the sides are the rest of the hull of the eight projected corners (boxes are convex
// and the generated ones never hide each other).
std::vector<detect::SegmentedDetection> truth_instances(const TruthScene& t, const MaskError& e) {
  std::vector<detect::SegmentedDetection> out;
  for (const synth::WorkplaneBox& box : t.spec.boxes) {
    std::vector<cv::Point> all, top;
    const auto corners = synth::box_corners_in_board(box);
    for (int k = 0; k < 8; ++k) {
      const auto p = t.spec.camera.project(corners[std::size_t(k)]);
      if (!p) continue;
      const cv::Point q(int(std::lround(p->x * 256)), int(std::lround(p->y * 256)));
      all.push_back(q);
      if (k >= 4) top.push_back(q);
    }
    std::vector<cv::Point> hull;
    cv::convexHull(all, hull);
    const cv::Size size = t.scene.bgr.size();
    cv::Mat top_mask = cv::Mat::zeros(size, CV_8U), silhouette = cv::Mat::zeros(size, CV_8U);
    cv::fillConvexPoly(top_mask, top, 255, cv::LINE_8, 8);
    cv::fillConvexPoly(silhouette, hull, 255, cv::LINE_8, 8);
    grow(silhouette, e.silhouette_px);
    grow(top_mask, e.top_px);
    top_mask &= silhouette;
    out.push_back(polygon_instance(0, top_mask));
    out.push_back(polygon_instance(1, silhouette & ~top_mask));
  }
  return out;
}

cv::Point2d truth_in_plane(const TruthScene& t, const cv::Point2d& world) {
  const BoardSpec board{t.spec.board_squares_x - 1, t.spec.board_squares_y - 1, t.spec.square_mm};
  const BoardFrame frame =
      board_frame_from_grid(t.grid_corners, board, t.cal.origin, t.cal.x_clockwise);
  const cv::Vec2d q = frame.plane_from_grid *
                      cv::Vec3d(world.x / t.spec.square_mm - 1, world.y / t.spec.square_mm - 1, 1);
  return {q[0], q[1]};
}

class ModelFacesOnGeneratedBoxes : public ::testing::TestWithParam<MaskError> {};

TEST_P(ModelFacesOnGeneratedBoxes, LocateWithinTolerance) {
  const MaskError e = GetParam();
  double naive = 0, corrected = 0, cuboid = 0, height = 0;
  int n = 0;
  for (uint64_t seed : seeds()) {
    SCOPED_TRACE(seed);
    const TruthScene& t = truth_scene(seed);
    const ModelFacesReport faces = pair_faces(truth_instances(t, e), {0, 1, true}, {});
    ASSERT_EQ(faces.objects.size(), t.spec.boxes.size());
    EXPECT_EQ(faces.unpaired_sides, 0);
    const LocateReport report = locate_objects(t.cal, t.scene.bgr, {}, nullptr, &faces.objects);
    ASSERT_TRUE(report.ok()) << report.reason;
    EXPECT_EQ(report.object_finder, "segmentation-model");
    ASSERT_EQ(report.objects.size(), t.spec.boxes.size());
    for (std::size_t k = 0; k < t.spec.boxes.size(); ++k) {
      const LocatedObject& o = report.objects[k];
      const cv::Point2d want = truth_in_plane(t, t.spec.boxes[k].center_in_board);
      ASSERT_TRUE(o.corrected_center_mm && o.cuboid) << k;
      naive += cv::norm(o.naive_center_mm - want);
      corrected += cv::norm(*o.corrected_center_mm - want);
      cuboid += cv::norm(o.cuboid->center_in_plane - want);
      height += std::abs(o.cuboid->height_mm - t.spec.boxes[k].height_mm);
      ++n;
    }
  }
  naive /= n, corrected /= n, cuboid /= n, height /= n;
  std::printf(
      "top %+d px, silhouette %+d px, %d boxes: mean error naive %.2f, corrected %.2f, cuboid "
      "%.2f mm; cuboid |dH| %.2f mm\n",
      e.top_px, e.silhouette_px, n, naive, corrected, cuboid, height);
  EXPECT_GT(naive, 2.0);  // the boxes' heights matter on these scenes
  EXPECT_LT(corrected, e.max_corrected_mm);
  EXPECT_LT(cuboid, e.max_cuboid_mm);
}

// Perfect masks (the targets are 1.0 mm corrected and 0.5 mm cuboid), then a model whose
// top/sides boundary or outline is off by one or two pixels.
INSTANTIATE_TEST_SUITE_P(MaskErrors, ModelFacesOnGeneratedBoxes,
                         ::testing::Values(MaskError{0, 0, 0.3, 0.3}, MaskError{1, 0, 0.6, 0.6},
                                           MaskError{-2, 0, 2.5, 1.0}, MaskError{0, 2, 1.5, 1.0},
                                           MaskError{0, -2, 1.5, 1.5}),
                         [](const ::testing::TestParamInfo<MaskError>& info) {
                           // e.g. "top_plus1_outline_0": readable names in ctest's list.
                           auto px = [](int v) {
                             return (v < 0 ? "minus" : "plus") + std::to_string(std::abs(v));
                           };
                           return "top_" + px(info.param.top_px) + "_outline_" +
                                  px(info.param.silhouette_px);
                         });

}  // namespace
}  // namespace camruler::plane
