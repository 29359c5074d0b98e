// The stereo commands on bad input: one sentence and a documented exit code, never a crash.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <unistd.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>

namespace {

namespace fs = std::filesystem;

struct Result {
  int code = -1;
  std::string out;
};

Result run(const std::string& args) {
  const fs::path log =
      fs::temp_directory_path() / cv::format("camruler_stereo_cli_%d.log", int(::getpid()));
  std::string cmd = CAMRULER_BINARY;
  cmd += ' ';
  cmd += args;
  cmd += " > ";
  cmd += log.string();
  cmd += " 2>&1";
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(log);
  std::stringstream s;
  s << in.rdbuf();
  r.out = s.str();
  fs::remove(log);
  return r;
}

class StereoCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(CAMRULER_BINARY)) GTEST_SKIP() << "camruler is not built";
    dir_ = fs::temp_directory_path() / cv::format("camruler_stereo_cli_%d", int(::getpid()));
    fs::create_directories(dir_ / "l");
    fs::create_directories(dir_ / "r");
    cv::Mat img(120, 160, CV_8UC3);
    cv::RNG rng(3);
    rng.fill(img, cv::RNG::UNIFORM, 0, 255);
    cv::GaussianBlur(img, img, cv::Size(0, 0), 1.5);
    const cv::Matx23d shift(1, 0, -6, 0, 1, 0);
    cv::Mat right;
    cv::warpAffine(img, right, shift, img.size());
    for (int i = 1; i <= 3; ++i) {
      const std::string name = cv::format("f%d.png", i);
      cv::imwrite((dir_ / "l" / name).string(), img);
      if (i <= 2) cv::imwrite((dir_ / "r" / name).string(), right);
    }
    std::ofstream(dir_ / "boxes.txt")
        << "1,7,40,30,50,40,0.9,-1,-1,-1\n2,7,40,30,50,40,0.9,-1,-1,-1\n";
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(StereoCli, SidesOfDifferentLengthsAreRefused) {
  const Result r = run("stereo run --left " + path("l") + " --right " + path("r") + " --boxes " +
                       path("boxes.txt") + " --focal 500 --baseline 60");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("same number"), std::string::npos) << r.out;
}

TEST_F(StereoCli, SuppliedBoxesAreMeasuredWithTheirIds) {
  fs::remove(dir_ / "l" / "f3.png");
  const Result r = run("stereo run --left " + path("l") + " --right " + path("r") + " --boxes " +
                       path("boxes.txt") + " --focal 500 --baseline 60");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"id\":7"), std::string::npos) << r.out;
  std::istringstream lines(r.out);
  std::string line;
  std::getline(lines, line);
  const nlohmann::json frame = nlohmann::json::parse(line);
  ASSERT_EQ(frame["objects"].size(), 1u);
  const auto& object = frame["objects"][0];
  EXPECT_EQ(object["id"], 7);
  EXPECT_TRUE(object["matched"]);
  EXPECT_EQ(object["matched_by"], "patches");  // the default method
  EXPECT_NEAR(object["disparity_px"].get<double>(), 6.0, 0.1);
  EXPECT_NEAR(object["distance_mm"].get<double>(), 5000, 50);  // 500 px * 60 mm / 6 px
  EXPECT_NEAR(object["width_mm"].get<double>(), 500, 5);       // 50 px * 5000 mm / 500 px
  EXPECT_NE(r.out.find("\"summary\""), std::string::npos);
  EXPECT_NE(r.out.find("\"match\""), std::string::npos);
}

TEST_F(StereoCli, ACalibrationForAnotherImageSizeIsRefused) {
  {
    std::ofstream yml(path("rig.yml"));
    yml << "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n";
    for (const char* m : {"M1", "M2"})
      yml << m
          << ": !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 500., 0., 80., 0., "
             "500., 60., 0., 0., 1. ]\n";
    for (const char* d : {"D1", "D2"})
      yml << d
          << ": !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ 0., 0., 0., 0., 0. "
             "]\n";
    yml << "R: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 1., 0., 0., 0., 1., "
           "0., 0., 0., 1. ]\n";
    yml << "T: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [ -60., 0., 0. ]\n";
  }
  fs::remove(dir_ / "l" / "f3.png");
  const Result r = run("stereo run --left " + path("l") + " --right " + path("r") + " --boxes " +
                       path("boxes.txt") + " --calib " + path("rig.yml"));
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("640x480"), std::string::npos) << r.out;
}

TEST_F(StereoCli, ANeverFoundChessboardAndBadOptionsGetTheirCodes) {
  fs::remove(dir_ / "l" / "f3.png");
  Result r = run("stereo calibrate --left " + path("l") + " --right " + path("r") + " --board 9x6");
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("not found"), std::string::npos) << r.out;
  r = run("calibrate " + path("l") + " --board 9by6");
  EXPECT_EQ(r.code, 2) << r.out;
  r = run("stereo run --left " + path("l") + " --right " + path("r") +
          " --focal 500 --baseline 60");
  EXPECT_EQ(r.code, 2) << r.out;
  r = run("stereo run --left /nonexistent.mp4 --right " + path("r") + " --boxes " +
          path("boxes.txt") + " --focal 500 --baseline 60");
  EXPECT_EQ(r.code, 3) << r.out;
  r = run("stereo fit /nonexistent.csv -o " + path("m.yml"));
  EXPECT_EQ(r.code, 3) << r.out;
}

TEST_F(StereoCli, PatchesMeasureAnOccludedBoxAtItsOwnDepth) {
  // A far object (disparity 8) whose lower right, 61% of its box, is hidden by a nearer one
  // (disparity 20), on a background at disparity 3. Matched on its own, the far box measures the
  // near object (about 20 px); with the overlap given to the nearer box, its own 8 px (within a
  // pixel: beside the near object part of it is hidden in the right image only).
  auto texture = [](uint64_t seed) {
    cv::Mat img(240, 320, CV_8U);
    cv::RNG rng(seed);
    rng.fill(img, cv::RNG::UNIFORM, 0, 255);
    cv::GaussianBlur(img, img, cv::Size(0, 0), 1.5);
    cv::normalize(img, img, 20, 235, cv::NORM_MINMAX);
    return img;
  };
  auto moved = [](const cv::Mat& img, double d) {
    cv::Mat out;
    cv::warpAffine(img, out, cv::Matx23d(1, 0, -d, 0, 1, 0), img.size(), cv::INTER_CUBIC,
                   cv::BORDER_REFLECT);
    return out;
  };
  const cv::Mat background = texture(41);
  cv::Mat left = background.clone(), right = moved(background, 3);
  const cv::Rect far_rect(100, 50, 110, 90), near_rect(130, 65, 130, 125);
  for (const auto& [rect, d, seed] : {std::tuple{far_rect, 8.0, 42}, {near_rect, 20.0, 43}}) {
    const cv::Mat object = texture(uint64_t(seed));
    object(rect).copyTo(left(rect));
    moved(object, d)(rect - cv::Point(int(d), 0)).copyTo(right(rect - cv::Point(int(d), 0)));
  }
  fs::create_directories(dir_ / "ol");
  fs::create_directories(dir_ / "or");
  cv::imwrite((dir_ / "ol" / "f1.png").string(), left);
  cv::imwrite((dir_ / "or" / "f1.png").string(), right);
  std::ofstream(dir_ / "two.txt") << "1,1,100,50,110,90,0.9,-1,-1,-1\n"
                                  << "1,2,130,65,130,125,0.9,-1,-1,-1\n";
  const Result r = run("stereo run --left " + path("ol") + " --right " + path("or") + " --boxes " +
                       path("two.txt") + " --focal 500 --baseline 60" + " --method patches");
  ASSERT_EQ(r.code, 0) << r.out;
  std::istringstream lines(r.out);
  std::string line;
  std::getline(lines, line);
  const nlohmann::json frame = nlohmann::json::parse(line);
  ASSERT_EQ(frame["objects"].size(), 2u) << line;
  for (const auto& object : frame["objects"]) {
    ASSERT_TRUE(object["matched"]) << line;
    const double expected = object["id"] == 1 ? 8.0 : 20.0;
    EXPECT_NEAR(object["disparity_px"].get<double>(), expected, 1.0) << line;
    ASSERT_TRUE(object.contains("box3d")) << line;  // the 3D extent, or why there is none
    EXPECT_TRUE(object["box3d"].contains("points")) << line;
  }
}

TEST_F(StereoCli, RenderedPairsWithSynthGtTruthAreEvaluated) {
  // One rendered pair of the synth-gt/1 stereo kind: the setup's texture at disparity 6 seen by a
  // rectified rig of f 500 px and B 60 mm, so every point lies at Z = 5000 mm. A second truth
  // file of another kind is skipped with a sentence, not read as a scene.
  fs::create_directories(dir_ / "renders");
  fs::copy_file(dir_ / "l" / "f1.png", dir_ / "renders" / "0000.png");
  fs::copy_file(dir_ / "r" / "f1.png", dir_ / "renders" / "0000_right.png");
  nlohmann::json truth = {{"schema", "synth-gt/1"},
                          {"mode", "stereo"},
                          {"image", "0000.png"},
                          {"image_right", "0000_right.png"},
                          {"rig",
                           {{"rectified", true},
                            {"baseline_mm", 60.0},
                            {"K", {{500, 0, 80}, {0, 500, 60}, {0, 0, 1}}}}},
                          {"objects",
                           {{{"id", 0},
                             {"label", "box"},
                             {"shape", "box"},
                             {"left", {{"bbox_px", {39.5, 29.5, 89.5, 69.5}}}},
                             {"front_face",
                              {{"Z_left_mm", 5000.0},
                               {"width_mm", 500.0},
                               {"height_mm", 400.0},
                               {"cos_angle_to_left_camera", 1.0}}}}}}};
  std::ofstream(dir_ / "renders" / "0000.json") << truth.dump();
  std::ofstream(dir_ / "renders" / "0001.json") << R"({"schema":"synth-gt/1","mode":"mono"})";
  const Result r = run("eval stereo --renders " + path("renders") + " --per-object");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("1 pairs, 1 objects"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0001.json: not a synth-gt/1 stereo scene, skipped"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("no result    0 of 1"), std::string::npos) << r.out;
  // 50 x 40 px at 5000 mm and f 500: 500 x 400 mm; the disparity within 0.1 px of 6.
  for (const char* figure : {"distance     1 objects  ", "width        1 objects  "}) {
    const size_t at = r.out.find(figure);
    ASSERT_NE(at, std::string::npos) << r.out;
    EXPECT_GT(std::stod(r.out.substr(at + std::string(figure).size())), 98.3) << r.out;
  }
}

}  // namespace
