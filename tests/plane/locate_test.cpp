#include "camruler/plane/locate.h"
#include "calibrated_scene.h"
#include "camruler/io/locate_json.h"
#include "camruler/io/plane_calibration_io.h"
#include "camruler/synth/workplane_scene.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <filesystem>

namespace camruler::plane {
namespace {

cv::Point2d truth_in_plane(const Calibrated& c, const cv::Point2d& world) {
  const BoardSpec board{c.spec.board_squares_x - 1, c.spec.board_squares_y - 1, c.spec.square_mm};
  const BoardFrame frame =
      board_frame_from_grid(c.empty.grid_corners_in_image, board, c.cal.origin, c.cal.x_clockwise);
  const cv::Vec2d q = frame.plane_from_grid *
                      cv::Vec3d(world.x / c.spec.square_mm - 1, world.y / c.spec.square_mm - 1, 1);
  return {q[0], q[1]};
}

// The reported object whose naive centre lies nearest to `want` (nullptr when none).
const LocatedObject* nearest_object(const LocateReport& report, const cv::Point2d& want) {
  const LocatedObject* best = nullptr;
  for (const auto& o : report.objects)
    if (!best || cv::norm(o.naive_center_mm - want) < cv::norm(best->naive_center_mm - want))
      best = &o;
  return best;
}

TEST(Locate, GeneratedBoxesAreLocatedBetterThanTheNaiveCentre) {
  double naive = 0, corrected = 0, pose = 0, cuboid = 0;
  int n = 0;
  for (uint64_t seed : {4u, 6u}) {
    SCOPED_TRACE(seed);
    const Calibrated c = make(seed, true);
    const LocateReport report = locate_objects(c.cal, c.scene.bgr, {});
    ASSERT_TRUE(report.ok()) << report.reason;
    ASSERT_EQ(report.objects.size(), c.scene.boxes.size());
    for (const auto& truth : c.scene.boxes) {
      const cv::Point2d want = truth_in_plane(c, truth.box.center_in_board);
      const LocatedObject* best = nearest_object(report, want);
      ASSERT_TRUE(best);
      ASSERT_TRUE(best->corrected_center_mm && best->corrected_pose_center_mm && best->cuboid);
      naive += cv::norm(best->naive_center_mm - want);
      EXPECT_EQ(best->corrected_method, "pose-height");
      ASSERT_TRUE(best->uniform_shift_center_mm);
      corrected += cv::norm(*best->uniform_shift_center_mm - want);
      pose += cv::norm(*best->corrected_pose_center_mm - want);
      cuboid += cv::norm(best->cuboid->center_in_plane - want);
      EXPECT_NEAR(best->cuboid->height_mm, truth.box.height_mm, 1.5);
      ++n;
    }
  }
  naive /= n, corrected /= n, pose /= n, cuboid /= n;
  EXPECT_GT(naive, 2.0);  // the boxes' sides do shift the silhouette
  EXPECT_LT(corrected, naive);
  EXPECT_LT(pose, 0.5);
  EXPECT_LT(cuboid, 0.5);
}

TEST(Locate, EmptyBoardHasNoObjects) {
  const Calibrated c = make(7, false);
  const LocateReport report = locate_objects(c.cal, c.empty.bgr, {});
  ASSERT_TRUE(report.ok());
  EXPECT_TRUE(report.objects.empty());
}

TEST(Locate, ImageOfAnotherSizeIsRefusedWithAReason) {
  const Calibrated c = make(7, false);
  cv::Mat smaller;
  cv::resize(c.scene.bgr, smaller, cv::Size(), 0.5, 0.5);
  const LocateReport report = locate_objects(c.cal, smaller, {});
  EXPECT_FALSE(report.ok());
  EXPECT_NE(report.reason.find("1600x1200"), std::string::npos);
}

TEST(Locate, StraightDownViewWithoutPoseIsMarkedNotCrashed) {
  synth::WorkplaneSceneSpec spec;
  spec.camera = synth::look_at_board({150, 112, 520}, {150, 112, 0}, 0, 1500, 1600, 1200);
  synth::WorkplaneBox box;
  box.center_in_board = {150, 112};
  spec.boxes = {box};
  const auto empty = synth::render_workplane(spec, false);
  const auto scene = synth::render_workplane(spec, true);
  auto cal = calibrate_board(empty.bgr, {11, 8, 25}, {});
  ASSERT_TRUE(cal.calibration) << cal.reason;
  const LocateReport report = locate_objects(*cal.calibration, scene.bgr, {});
  ASSERT_TRUE(report.ok());
  ASSERT_EQ(report.objects.size(), 1u);
  const LocatedObject& o = report.objects[0];
  if (!report.pose_known) {
    EXPECT_FALSE(o.reliable);
    EXPECT_FALSE(o.warnings.empty());
  }
  // Seen from straight above its centre, the silhouette's centre is the box's.
  EXPECT_LT(cv::norm(o.naive_center_mm - cv::Point2d(150, 112)), 1.0);
}

TEST(PlaneCalibrationIo, YamlRoundTripKeepsTheMapping) {
  const Calibrated c = make(4, true);
  const std::string path =
      (std::filesystem::temp_directory_path() / "camruler_plane_test.yaml").string();
  ASSERT_EQ(io::write_plane_calibration(path, c.cal), "");
  auto read = io::read_plane_calibration(path);
  ASSERT_TRUE(std::holds_alternative<PlaneCalibration>(read)) << read.error().message;
  const PlaneCalibration& back = std::get<PlaneCalibration>(read);
  EXPECT_EQ(back.image_size, c.cal.image_size);
  EXPECT_EQ(back.board.inner_cols, c.cal.board.inner_cols);
  EXPECT_EQ(back.corners_in_image.size(), c.cal.corners_in_image.size());
  ASSERT_TRUE(back.pose);
  EXPECT_TRUE(back.pose->from_given_intrinsics);
  EXPECT_EQ(back.up_sign, c.cal.up_sign);
  for (cv::Point2d px : {cv::Point2d(400, 300), cv::Point2d(1200, 900)}) {
    EXPECT_LT(cv::norm(plane_from_pixel(back, px) - plane_from_pixel(c.cal, px)), 1e-9);
    EXPECT_LT(
        cv::norm(*pixel_from_plane(back, {50, 60, 20}) - *pixel_from_plane(c.cal, {50, 60, 20})),
        1e-9);
  }
  std::filesystem::remove(path);
}

TEST(PlaneCalibrationIo, WrongFilesGiveSentences) {
  auto missing = io::read_plane_calibration("/nonexistent/plane.yaml");
  ASSERT_TRUE(!missing.has_value());
  EXPECT_NE(missing.error().message.find("does not exist"), std::string::npos);
  const std::string path =
      (std::filesystem::temp_directory_path() / "camruler_not_plane.yaml").string();
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "camera_matrix" << cv::Mat(cv::Matx33d(1000, 0, 320, 0, 1000, 240, 0, 0, 1));
    fs << "image_width" << 640 << "image_height" << 480;
  }
  auto other = io::read_plane_calibration(path);
  ASSERT_TRUE(!other.has_value());
  EXPECT_NE(other.error().message.find("plane calibrate"), std::string::npos);
  auto intrinsics = io::read_camera_intrinsics(path);
  ASSERT_TRUE(std::holds_alternative<CameraIntrinsics>(intrinsics));
  EXPECT_EQ(std::get<CameraIntrinsics>(intrinsics).image_size, cv::Size(640, 480));
  std::filesystem::remove(path);
}

TEST(LocateJson, ReportHasSchemaAndCentres) {
  const Calibrated c = make(3, true);
  const LocateReport report = locate_objects(c.cal, c.scene.bgr, {});
  const nlohmann::json j = io::locate_report_to_json(report, c.cal, "scene.png");
  EXPECT_EQ(j["schema"], io::kLocateSchema);
  EXPECT_EQ(j["objects"].size(), report.objects.size());
  ASSERT_FALSE(report.objects.empty());
  EXPECT_TRUE(j["objects"][0]["cuboid"].is_object());
  EXPECT_EQ(j["objects"][0]["center_mm"].size(), 2u);
  EXPECT_EQ(j["objects"][0]["corrected_method"], "pose-height");
  EXPECT_EQ(j["objects"][0]["uniform_shift_center_mm"].size(), 2u);
  EXPECT_TRUE(j["objects"][0]["height_from_edges_mm"].is_number());
}

TEST(LocateJson, CalibrationSaysWhichEmptyPhotoIsKeptOnlyWhenOneIs) {
  PlaneCalibration cal;
  EXPECT_FALSE(io::plane_calibration_to_json(cal).contains("background"));
  cal.background = BackgroundReference{"cell/empty.jpg", cv::Size(2592, 1944), "fnv1a64:0123"};
  const nlohmann::json j = io::plane_calibration_to_json(cal)["background"];
  EXPECT_EQ(j["image"], "cell/empty.jpg");
  EXPECT_EQ(j["image_size"], nlohmann::json::array({2592, 1944}));
  EXPECT_EQ(j["hash"], "fnv1a64:0123");
}

// The failure that hysteresis fixes: a dark purple box whose shaded side stands over black
// squares differs from them by less than the plain threshold, so without the weak pixels the
// object fell apart in two pieces (one of them spurious, the cuboid off by 25 mm).
Calibrated dark_side_over_dark_squares() {
  synth::WorkplaneSceneSpec spec = synth::random_workplane_scene({}, 11);
  spec.boxes.resize(1);  // the purple box, 56 x 52 x 60 mm
  return calibrated_scene(std::move(spec), true);
}

TEST(Locate, DarkSideOverDarkSquaresIsOneObject) {
  const Calibrated c = dark_side_over_dark_squares();
  ASSERT_EQ(c.scene.boxes.size(), 1u);
  const cv::Point2d want = truth_in_plane(c, c.scene.boxes[0].box.center_in_board);
  const LocateReport report = locate_objects(c.cal, c.scene.bgr, {});
  ASSERT_TRUE(report.ok()) << report.reason;
  ASSERT_EQ(report.objects.size(), 1u);
  const LocatedObject& o = report.objects[0];
  EXPECT_TRUE(o.reliable);
  ASSERT_TRUE(o.cuboid && o.corrected_pose_center_mm);
  EXPECT_LT(cv::norm(o.cuboid->center_in_plane - want), 0.5);
  EXPECT_NEAR(o.cuboid->height_mm, c.scene.boxes[0].box.height_mm, 1.0);
  EXPECT_LT(cv::norm(*o.corrected_pose_center_mm - want), 1.0);
}

// A wide side beside a narrow one (seed 10, the 49 mm box): Algorithm 1's start has the narrow
// side's outer edge as its nearest E_l point, so the paper's neighbourhood of k = 200 ends never
// reaches the point below it and the uniform shift is 24 mm off; all of E_l (k = 0, the
// default) finds it. The pose-corrected centre does not depend on V_ul's end.
TEST(Locate, AllLowerEdgeCandidatesFindTheShiftANeighbourhoodMisses) {
  const Calibrated c = make(10, true);
  ASSERT_EQ(c.scene.boxes.size(), 3u);
  const cv::Point2d want = truth_in_plane(c, c.scene.boxes[2].box.center_in_board);
  auto error_with_k = [&](int k, bool pose) {
    LocateOptions options;
    options.k = k;
    options.fit_cuboid = false;
    const LocateReport report = locate_objects(c.cal, c.scene.bgr, options);
    double best = 1e9;
    for (const LocatedObject& o : report.objects) {
      const auto& got = pose ? o.corrected_pose_center_mm : o.uniform_shift_center_mm;
      if (got && cv::norm(o.naive_center_mm - want) < 40)
        best = std::min(best, cv::norm(*got - want));
    }
    return best;
  };
  EXPECT_GT(error_with_k(200, false), 10.0);
  EXPECT_LT(error_with_k(0, false), 4.0);
  EXPECT_LT(error_with_k(200, true), 1.0);
}

TEST(Locate, WithoutWeakPixelsTheDarkSideIsLost) {
  // The same scene with hysteresis off: shows that the test above depends on it.
  const Calibrated c = dark_side_over_dark_squares();
  const cv::Point2d want = truth_in_plane(c, c.scene.boxes[0].box.center_in_board);
  LocateOptions options;
  options.finding.weak_threshold = options.finding.threshold;
  const LocateReport report = locate_objects(c.cal, c.scene.bgr, options);
  ASSERT_TRUE(report.ok()) << report.reason;
  bool wrong = report.objects.size() != 1;
  for (const LocatedObject& o : report.objects)
    wrong = wrong || !o.cuboid || cv::norm(o.cuboid->center_in_plane - want) > 2.0;
  EXPECT_TRUE(wrong);
}

// Cast shadows (the light from above at a slant): the board in a box's shadow darkens by the
// same factor on its dark and light squares, which the shadow model takes out of the object.
struct ShadowErrors {
  double cuboid_mm = 0, corrected_mm = 0;
  int found = 0, truths = 0;
};

ShadowErrors shadow_scene_errors(bool remove_shadows) {
  ShadowErrors e;
  int n = 0;
  for (uint64_t seed : {6u, 8u, 9u}) {
    synth::RandomWorkplaneOptions o;
    o.cast_shadows = true;
    const Calibrated c = make(seed, true, o);
    LocateOptions options;
    options.finding.remove_shadows = remove_shadows;
    const LocateReport report = locate_objects(c.cal, c.scene.bgr, options);
    EXPECT_TRUE(report.ok()) << report.reason;
    e.found += int(report.objects.size());
    e.truths += int(c.scene.boxes.size());
    for (const auto& truth : c.scene.boxes) {
      const cv::Point2d want = truth_in_plane(c, truth.box.center_in_board);
      const LocatedObject* best = nearest_object(report, want);
      if (!best || !best->cuboid || !best->corrected_pose_center_mm) {
        e.cuboid_mm += 100, e.corrected_mm += 100, ++n;  // a miss counts as a large error
        continue;
      }
      e.cuboid_mm += cv::norm(best->cuboid->center_in_plane - want);
      e.corrected_mm += cv::norm(*best->corrected_pose_center_mm - want);
      ++n;
    }
  }
  e.cuboid_mm /= n, e.corrected_mm /= n;
  return e;
}

TEST(Locate, CastShadowsOnTheBoardAreNotPartOfTheObjects) {
  const ShadowErrors with_model = shadow_scene_errors(true);
  EXPECT_EQ(with_model.found, with_model.truths);
  EXPECT_LT(with_model.cuboid_mm, 0.6);     // measured 0.29
  EXPECT_LT(with_model.corrected_mm, 0.6);  // 0.12
  // Without it the shadows are counted as the objects': both centres several mm off (8.0, 9.0).
  const ShadowErrors without = shadow_scene_errors(false);
  EXPECT_GT(without.cuboid_mm, 3.0);
  EXPECT_GT(without.corrected_mm, 3.0);
}

}  // namespace
}  // namespace camruler::plane
