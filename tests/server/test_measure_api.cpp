// POST /api/measure with the real pipeline behind the server: generated scenes with exact ground
// truth, the JSON identical to `camruler measure --json`, each bad field, bad images, and
// concurrent requests.
#include "camruler/io/image_loader.h"
#include "camruler/io/measure_json.h"
#include "camruler/server/measure_service.h"
#include "camruler/synth/scene.h"
#include "server_test_util.h"

#include <gtest/gtest.h>
#include <httplib.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <unistd.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>

namespace camruler::server {
namespace {

using nlohmann::json;

struct Scene {
  std::string jpeg;
  synth::SceneTruth truth;
};

// Rendered once per seed: rendering costs more than measuring.
const Scene& scene(uint64_t seed) {
  static std::map<uint64_t, Scene> cache;
  static std::mutex mutex;
  std::lock_guard lock(mutex);
  auto it = cache.find(seed);
  if (it != cache.end()) return it->second;
  synth::RandomSceneOptions options;
  options.width = 1200;
  options.height = 900;
  synth::SceneSpec spec = synth::random_scene(options, seed);
  spec.supersample = 1;
  synth::RenderedScene rendered = synth::render_scene(spec);
  std::vector<uchar> bytes;
  cv::imencode(".jpg", rendered.bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, 92});
  return cache[seed] = {std::string(bytes.begin(), bytes.end()), rendered.truth};
}

class MeasureApiTest : public ::testing::Test {
 protected:
  void start(MeasureServiceOptions service = {}, RequestGateOptions gate = {}) {
    ServerOptions options;
    options.gate = gate;
    ServerHandlers handlers;
    handlers.measure = make_measure_handler(service);
    server_ = std::make_unique<testing::RunningServer>(options, handlers);
    ASSERT_TRUE(server_->ok());
  }
  httplib::Result post(const std::string& image,
                       std::vector<std::pair<std::string, std::string>> fields = {},
                       const std::string& name = "scene.jpg") {
    httplib::Client client("127.0.0.1", server_->port());
    client.set_read_timeout(120);
    httplib::MultipartFormDataItems items{{"image", image, name, "image/jpeg"}};
    for (auto& [k, v] : fields) items.push_back({k, v, "", ""});
    return client.Post("/api/measure", items);
  }
  std::unique_ptr<testing::RunningServer> server_;
};

TEST_F(MeasureApiTest, AGeneratedSceneIsMeasuredWithinTolerance) {
  start();
  const Scene& s = scene(102);
  auto res = post(s.jpeg);
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body.substr(0, 400);
  const json report = json::parse(res->body);
  EXPECT_EQ(report["schema"], io::kMeasureSchema);
  EXPECT_EQ(report["image"]["name"], "scene.jpg");
  EXPECT_EQ(report["image"]["width"], 1200);
  EXPECT_EQ(report["units"], "mm");
  EXPECT_FALSE(report.contains("error"));
  ASSERT_EQ(report["objects"].size(), s.truth.objects.size());
  for (const synth::ObjectTruth& truth : s.truth.objects) {
    const json* best = nullptr;
    double best_d = 1e9;
    for (const json& o : report["objects"]) {
      const double d = std::hypot(o["center_px"][0].get<double>() - truth.center_in_image.x,
                                  o["center_px"][1].get<double>() - truth.center_in_image.y);
      if (d < best_d) best_d = d, best = &o;
    }
    ASSERT_LT(best_d, 15.0) << truth.kind;
    if (truth.kind == "triangle")
      continue;  // the truth's length/width of a triangle differ in definition
    const double L = truth.metrics.length_mm, W = truth.metrics.width_mm;
    EXPECT_NEAR((*best)["length"].get<double>(), L, std::max(1.5, 0.03 * L)) << truth.kind;
    EXPECT_NEAR((*best)["width"].get<double>(), W, std::max(1.5, 0.03 * W)) << truth.kind;
  }
}

// A photo over 8 megapixels, as phones take them: the server decodes it as the CLI does (half
// size), so the page and `camruler measure --json` give the same confidence and sizes, byte for
// byte.
TEST_F(MeasureApiTest, TheJsonIsExactlyWhatTheCliWrites) {
  start();
  const Scene& s = scene(102);
  cv::Mat small = cv::imdecode(std::vector<uchar>(s.jpeg.begin(), s.jpeg.end()), cv::IMREAD_COLOR);
  cv::Mat large;
  cv::resize(small, large, cv::Size(), 3, 3, cv::INTER_CUBIC);  // 3600 x 2700, 9.7 megapixels
  std::vector<uchar> bytes;
  cv::imencode(".jpg", large, bytes, {cv::IMWRITE_JPEG_QUALITY, 90});
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("camruler_api_cli_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "photo.jpg", std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  const std::string cmd = "cd '" + dir.string() +
                          "' && '" CAMRULER_BINARY
                          "' measure photo.jpg -u cm --json out.json >/dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream cli_file(dir / "out.json");
  const json cli = json::parse(cli_file);
  std::filesystem::remove_all(dir);

  auto res = post(std::string(bytes.begin(), bytes.end()), {{"units", "cm"}}, "photo.jpg");
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body.substr(0, 300);
  EXPECT_EQ(json::parse(res->body), cli);
}

// The page's corner drag: the sheet's corners sent back (here the ones found) measure the same
// objects without a search; malformed corners are a 400 naming the field.
TEST_F(MeasureApiTest, GivenCornersMeasureWithoutASearch) {
  start();
  const Scene& s = scene(102);
  auto found = post(s.jpeg);
  ASSERT_TRUE(found);
  ASSERT_EQ(found->status, 200);
  const json a = json::parse(found->body);
  std::string corners;
  for (const json& c : a["reference"]["corners_px"])
    corners += (corners.empty() ? "" : ";") + std::to_string(c[0].get<double>()) + "," +
               std::to_string(c[1].get<double>());
  auto given = post(s.jpeg, {{"corners", corners}, {"min_confidence", "0.99"}});
  ASSERT_TRUE(given);
  ASSERT_EQ(given->status, 200) << given->body.substr(0, 300);
  const json b = json::parse(given->body);
  EXPECT_EQ(b["reference"]["confidence"], 1.0);
  ASSERT_EQ(b["objects"].size(), a["objects"].size());
  for (size_t i = 0; i < a["objects"].size(); ++i)
    EXPECT_NEAR(b["objects"][i]["length"].get<double>(), a["objects"][i]["length"].get<double>(),
                0.3);
  for (const char* bad :
       {"1,2;3,4;5,6", "0,0;0,0;0,0;0,0", "a,b;1,2;3,4;5,6", "1,2;3,4;5,6;7,8;9,9"}) {
    auto r = post(s.jpeg, {{"corners", bad}});
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 400) << bad;
    EXPECT_NE(r->body.find("corners"), std::string::npos) << bad;
  }
}

// A coin instead of a sheet: the page's "Coin or disc" choice sends reference=disc:D. The reply
// is what `camruler measure --reference disc:D --json` writes, marked as not perspective-corrected.
TEST_F(MeasureApiTest, ACoinReferenceIsMeasuredAsTheCliDoes) {
  start();
  synth::RandomSceneOptions o;
  o.width = 1200;
  o.height = 900;
  o.reference = *parse_reference_spec("disc:24.26");
  o.max_tilt_deg = 5;
  o.lighting = synth::Lighting::kControlled;
  synth::SceneSpec spec = synth::random_scene(o, 7);
  spec.supersample = 1;
  std::vector<uchar> bytes;
  cv::imencode(".jpg", synth::render_scene(spec).bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, 92});
  const std::string jpeg(bytes.begin(), bytes.end());
  auto res = post(jpeg, {{"reference", "disc:24.26"}}, "coin.jpg");
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body.substr(0, 400);
  const json body = json::parse(res->body);
  EXPECT_EQ(body["reference"]["shape"], "disc");
  EXPECT_EQ(body["reference"]["perspective_corrected"], false);
  EXPECT_FALSE(body["objects"].empty());
  measure::MeasureOptions options;
  options.reference = *parse_reference_spec("disc:24.26");
  const json direct = io::measure_report_to_json(
      measure::measure_image(cv::imdecode(bytes, cv::IMREAD_COLOR), options),
      LengthUnit::kMillimetre, "coin.jpg");
  EXPECT_EQ(body, direct);
}

TEST_F(MeasureApiTest, APhotoWithoutASheetIs422WithMessageAndHint) {
  start();
  cv::Mat grey(480, 640, CV_8UC3, cv::Scalar(90, 90, 90));
  std::vector<uchar> bytes;
  cv::imencode(".png", grey, bytes);
  auto res = post(std::string(bytes.begin(), bytes.end()), {}, "grey.png");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 422);
  const json body = json::parse(res->body);
  EXPECT_EQ(body["schema"], io::kMeasureSchema);  // still the report, for the page to show
  EXPECT_EQ(body["error"]["code"], "no_reference");
  EXPECT_EQ(body["error"]["status"], 422);
  EXPECT_FALSE(body["error"]["message"].get<std::string>().empty());
  EXPECT_NE(body["error"]["hint"].get<std::string>().find("four corners"), std::string::npos);
  EXPECT_TRUE(body["objects"].empty());
}

TEST_F(MeasureApiTest, BadFieldsAreNamedIn400s) {
  start();
  const std::string jpeg = scene(102).jpeg;
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"reference", "banana"},     {"reference", "disc:-3"},
      {"units", "furlong"},        {"method", "magic"},
      {"detector", "best"},        {"object_height_mm", "-3"},
      {"object_height_mm", "1e9"}, {"min_confidence", "2"},
      {"min_confidence", "abc"},   {"colour", "red"}};
  for (const auto& [field, value] : bad) {
    auto res = post(jpeg, {{field, value}});
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 400) << field << "=" << value;
    const json body = json::parse(res->body);
    EXPECT_EQ(body["error"]["code"], "bad_field") << field;
    EXPECT_NE(body["error"]["message"].get<std::string>().find(field), std::string::npos) << field;
    EXPECT_EQ(body["error"]["field"], field);  // the web page names its own control for it
  }
  auto model = post(jpeg, {{"detector", "model"}});
  ASSERT_TRUE(model);
  EXPECT_EQ(model->status, 400);
  EXPECT_EQ(json::parse(model->body)["error"]["code"], "no_model");
}

TEST_F(MeasureApiTest, UndecodableImagesAreRefused) {
  start();
  const std::string jpeg = scene(102).jpeg;
  // A JPEG cut in half decodes (its missing rows grey) and the reply says it was truncated;
  // whether it measures depends on what the missing half held.
  auto cut = post(jpeg.substr(0, jpeg.size() / 2));
  ASSERT_TRUE(cut);
  EXPECT_TRUE(cut->status == 200 || cut->status == 422) << cut->status;
  const json cut_reply = json::parse(cut->body);
  EXPECT_EQ(cut_reply["image"]["truncated"], true) << cut->body.substr(0, 300);
  EXPECT_NE(cut_reply["notes"].dump().find("truncated"), std::string::npos);
  // PNG magic, zero size in the header, no image after it.
  auto garbage = post(std::string("\x89PNG\r\n\x1A\n", 8) + std::string(200, '\0'), {}, "x.png");
  ASSERT_TRUE(garbage);
  EXPECT_EQ(garbage->status, 415);
  EXPECT_EQ(json::parse(garbage->body)["error"]["code"], "unsupported_media_type");
}

TEST_F(MeasureApiTest, ImagesOverTheMegapixelLimitAre413) {
  MeasureServiceOptions service;
  service.max_megapixels = 0.5;
  start(service);
  auto big = post(scene(102).jpeg);  // 1.08 megapixels over a 0.5 limit
  ASSERT_TRUE(big);
  EXPECT_EQ(big->status, 413);
  EXPECT_EQ(json::parse(big->body)["error"]["code"], "image_too_large");
}

TEST_F(MeasureApiTest, ConcurrentMeasurementsAgreeWithEachOther) {
  start({}, {.workers = 2, .max_waiting = 16});
  const std::string a = scene(102).jpeg, b = scene(7).jpeg;
  std::vector<std::future<std::pair<int, std::string>>> futures;
  for (int i = 0; i < 8; ++i)
    futures.push_back(std::async(std::launch::async, [&, i] {
      auto res = post(i % 2 ? a : b);
      return res ? std::make_pair(res->status, res->body) : std::make_pair(-1, std::string());
    }));
  std::string first_a, first_b;
  for (int i = 0; i < 8; ++i) {
    auto [status, body] = futures[size_t(i)].get();
    ASSERT_EQ(status, 200) << i;
    std::string& first = i % 2 ? first_a : first_b;
    if (first.empty()) first = body;
    EXPECT_EQ(body, first) << "request " << i << " differs from the same photo's first answer";
  }
  EXPECT_NE(first_a, first_b);
}

TEST(ParseMeasureFields, DefaultsAndConversions) {
  auto parsed = parse_measure_fields({}, false);
  ASSERT_TRUE(std::holds_alternative<MeasureRequest>(parsed));
  const MeasureRequest& r = std::get<MeasureRequest>(parsed);
  EXPECT_EQ(r.options.reference.name, "a4");
  EXPECT_EQ(r.unit, LengthUnit::kMillimetre);
  EXPECT_EQ(r.options.method, measure::MeasureMethod::kPlane);
  EXPECT_FALSE(r.use_detector);
  EXPECT_FALSE(r.options.object_height_mm);

  auto custom = parse_measure_fields({{"reference", "100x150"},
                                      {"unit", "in"},
                                      {"method", "bbox"},
                                      {"object_height_mm", "12.5"},
                                      {"min_confidence", "0.7"},
                                      {"detector", "none"}},
                                     true);
  ASSERT_TRUE(std::holds_alternative<MeasureRequest>(custom));
  const MeasureRequest& c = std::get<MeasureRequest>(custom);
  EXPECT_DOUBLE_EQ(c.options.reference.short_mm, 100);
  EXPECT_DOUBLE_EQ(c.options.reference.long_mm, 150);
  EXPECT_EQ(c.unit, LengthUnit::kInch);
  EXPECT_EQ(c.options.method, measure::MeasureMethod::kBbox);
  EXPECT_DOUBLE_EQ(*c.options.object_height_mm, 12.5);
  EXPECT_DOUBLE_EQ(c.options.min_confidence, 0.7);
  EXPECT_FALSE(c.use_detector);  // the model is there, but the user chose none

  auto with_model = parse_measure_fields({}, true);
  EXPECT_TRUE(std::get<MeasureRequest>(with_model).use_detector);
  auto empty_height = parse_measure_fields({{"object_height_mm", ""}}, false);
  EXPECT_FALSE(std::get<MeasureRequest>(empty_height).options.object_height_mm);
}

TEST(MeasureFailureHint, EveryFailureHasOne) {
  using measure::MeasureFailure;
  EXPECT_EQ(measure_failure_hint(MeasureFailure::kNone), "");
  for (MeasureFailure f : {MeasureFailure::kNoReference, MeasureFailure::kLowConfidence,
                           MeasureFailure::kMultipleReferences, MeasureFailure::kPartialReference,
                           MeasureFailure::kInvalidOptions})
    EXPECT_FALSE(measure_failure_hint(f).empty());
}

}  // namespace
}  // namespace camruler::server
