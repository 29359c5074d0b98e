// POST /api/locate with the real work-plane pipeline: a generated board calibrated from its empty
// photo, then the photo with boxes located through the server; the JSON identical to the
// library's (what `camruler locate --json` writes); bad fields and a photo of the wrong size.
#include "camruler/io/locate_json.h"
#include "camruler/plane/locate.h"
#include "camruler/server/locate_service.h"
#include "camruler/synth/workplane_scene.h"
#include "server_test_util.h"

#include <gtest/gtest.h>
#include <httplib.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace camruler::server {
namespace {

using nlohmann::json;

std::string png(const cv::Mat& bgr) {
  std::vector<uchar> bytes;
  cv::imencode(".png", bgr, bytes);
  return {bytes.begin(), bytes.end()};
}

class LocateApiTest : public ::testing::Test {
 protected:
  void SetUp() override {
    synth::RandomWorkplaneOptions options;
    options.width = 1200;
    options.height = 900;
    options.f_px = 1100;
    synth::WorkplaneSceneSpec spec = synth::random_workplane_scene(options, 7);
    spec.supersample = 1;
    const synth::WorkplaneScene empty = synth::render_workplane(spec, false);
    scene_ = synth::render_workplane(spec, true);
    plane::BoardSpec board;
    board.inner_cols = spec.board_squares_x - 1;
    board.inner_rows = spec.board_squares_y - 1;
    board.square_mm = spec.square_mm;
    auto calibrated = plane::calibrate_board(empty.bgr, board, {});
    ASSERT_TRUE(calibrated.calibration) << calibrated.reason;
    calibration_ = *calibrated.calibration;
    LocateServiceOptions service;
    service.calibration = calibration_;
    ServerHandlers handlers;
    handlers.locate = make_locate_handler(service);
    server_ = std::make_unique<testing::RunningServer>(ServerOptions{}, handlers);
    ASSERT_TRUE(server_->ok());
  }
  httplib::Result post(const std::string& image,
                       std::vector<std::pair<std::string, std::string>> fields = {}) {
    httplib::Client client("127.0.0.1", server_->port());
    client.set_read_timeout(120);
    httplib::MultipartFormDataItems items{{"image", image, "boxes.png", "image/png"}};
    for (auto& [k, v] : fields) items.push_back({k, v, "", ""});
    return client.Post("/api/locate", items);
  }
  synth::WorkplaneScene scene_;
  plane::PlaneCalibration calibration_;
  std::unique_ptr<testing::RunningServer> server_;
};

TEST_F(LocateApiTest, LocatesTheBoxesAsTheLibraryDoes) {
  auto res = post(png(scene_.bgr));
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body.substr(0, 300);
  const json body = json::parse(res->body);
  EXPECT_EQ(body["schema"], io::kLocateSchema);
  const plane::LocateReport direct = plane::locate_objects(calibration_, scene_.bgr, {});
  ASSERT_TRUE(direct.ok());
  EXPECT_EQ(direct.objects.size(), scene_.boxes.size());
  json expected = io::locate_report_to_json(direct, calibration_, "boxes.png");
  // Timings differ from run to run; everything else must be the same.
  json got = body;
  for (json* j : {&expected, &got}) j->erase("timings_ms");
  EXPECT_EQ(got["objects"].size(), scene_.boxes.size());
  EXPECT_TRUE(got == expected) << "the server's report differs from the library's";
}

TEST_F(LocateApiTest, BadFieldsAndWrongSizesAreRefused) {
  const std::string photo = png(scene_.bgr);
  for (const auto& [field, value] : std::vector<std::pair<std::string, std::string>>{
           {"k", "-1"}, {"k", "12x"}, {"anchor", "middle"}, {"cuboid", "yes"}, {"colour", "red"}}) {
    auto res = post(photo, {{field, value}});
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 400) << field << "=" << value;
    EXPECT_NE(json::parse(res->body)["error"]["message"].get<std::string>().find(field),
              std::string::npos);
  }
  auto model = post(photo, {{"detector", "model"}});
  ASSERT_TRUE(model);
  EXPECT_EQ(model->status, 400);
  cv::Mat small;
  cv::resize(scene_.bgr, small, {600, 450});
  auto wrong = post(png(small));
  ASSERT_TRUE(wrong);
  EXPECT_EQ(wrong->status, 422);
  EXPECT_EQ(json::parse(wrong->body)["error"]["code"], "size_mismatch");
}

}  // namespace
}  // namespace camruler::server
