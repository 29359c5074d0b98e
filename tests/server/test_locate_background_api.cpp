// POST /api/locate with a background photo: boxes beside the board, found against the empty
// cell's photo sent as the second file field 'background' (or given to the service at start);
// a background of another size is a 422 with its sentence; finder=background without one a 400.
#include "../plane/exact_calibration.h"
#include "camruler/server/locate_service.h"
#include "camruler/synth/workplane_scene.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace camruler::server {
namespace {

std::string png(const cv::Mat& bgr) {
  std::vector<uchar> bytes;
  cv::imencode(".png", bgr, bytes);
  return {bytes.begin(), bytes.end()};
}

struct Cell {
  synth::WorkplaneScene empty, scene;
  plane::PlaneCalibration cal;
};

Cell beside_cell() {
  synth::RandomWorkplaneOptions o;
  o.width = 1200, o.height = 900, o.f_px = 1100;
  o.beside_board = true;
  o.min_boxes = 2;
  synth::WorkplaneSceneSpec spec = synth::random_workplane_scene(o, 4);
  spec.supersample = 1;
  Cell c;
  c.empty = synth::render_workplane(spec, false);
  c.scene = synth::render_workplane(spec, true);
  c.cal = plane::calibration_of(spec.camera);
  c.cal.board = {spec.board_squares_x - 1, spec.board_squares_y - 1, spec.square_mm};
  c.cal.board_size_mm = {spec.board_squares_x * spec.square_mm,
                         spec.board_squares_y * spec.square_mm};
  return c;
}

TEST(LocateBackgroundApi, TheSecondUploadIsTheEmptyCell) {
  const Cell c = beside_cell();
  LocateServiceOptions options;
  options.calibration = c.cal;
  const UploadHandler handler = make_locate_handler(options);
  Upload upload{png(c.scene.bgr), "image/png", "boxes.png", {}, png(c.empty.bgr)};
  const ApiReply reply = handler(upload);
  ASSERT_EQ(reply.status, 200) << reply.body.dump();
  EXPECT_EQ(reply.body["object_finder"], "background-difference");
  EXPECT_EQ(reply.body["objects"].size(), c.scene.boxes.size());

  // Without it the board finder runs (here on a calibration without corners: refused).
  upload.background.clear();
  EXPECT_EQ(handler(upload).body.dump().find("background-difference"), std::string::npos);

  upload.fields["finder"] = "background";
  EXPECT_EQ(handler(upload).status, 400);
}

TEST(LocateBackgroundApi, TheServiceBackgroundIsUsedAndABadOneRefused) {
  const Cell c = beside_cell();
  LocateServiceOptions options;
  options.calibration = c.cal;
  options.background = c.empty.bgr;
  const UploadHandler handler = make_locate_handler(options);
  const ApiReply reply = handler({png(c.scene.bgr), "image/png", "boxes.png", {}, {}});
  ASSERT_EQ(reply.status, 200) << reply.body.dump();
  EXPECT_EQ(reply.body["objects"].size(), c.scene.boxes.size());

  cv::Mat small;
  cv::resize(c.empty.bgr, small, {}, 0.5, 0.5);
  const ApiReply refused = handler({png(c.scene.bgr), "image/png", "boxes.png", {}, png(small)});
  EXPECT_EQ(refused.status, 422);
  EXPECT_NE(refused.body.dump().find("600x450"), std::string::npos) << refused.body.dump();
}

}  // namespace
}  // namespace camruler::server
