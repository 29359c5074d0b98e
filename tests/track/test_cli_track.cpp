// `camruler track` and `camruler eval track` as a user runs them: exit codes and messages.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

class CliTrack : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(CAMRULER_BINARY)) GTEST_SKIP() << "camruler binary not built";
    dir_ =
        fs::temp_directory_path() /
        ("camruler_cli_track_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  void write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name), std::ios::binary) << text;
  }
  std::string read(const std::string& name) const {
    std::ifstream in(path(name), std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  // Exit code of `camruler ARGS`, stdout and stderr kept in out.txt / err.txt.
  int run(const std::string& args) const {
    const std::string cmd = std::string(CAMRULER_BINARY) + " " + args + " > " + path("out.txt") +
                            " 2> " + path("err.txt");
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  fs::path dir_;
};

TEST_F(CliTrack, CorruptDetectionsFileNamesLineAndColumn) {
  write("det.txt", "1,-1,10,10,20,20,0.9,-1,-1,-1\n2,-1,10,ten,20,20,0.9,-1,-1,-1\n");
  EXPECT_EQ(run("track --detections " + path("det.txt")), 3);
  EXPECT_NE(read("err.txt").find("det.txt:2: column 4 (bb_top) is 'ten', not a number."),
            std::string::npos)
      << read("err.txt");
}

TEST_F(CliTrack, BadTrackerFileAndNameAreRefused) {
  write("det.txt", "1,-1,10,10,20,20,0.9,-1,-1,-1\n");
  write("t.yaml", "tracker_type: bytetrack\ntrack_buffer: -3\n");
  EXPECT_EQ(run("track --detections " + path("det.txt") + " --tracker " + path("t.yaml")), 3);
  EXPECT_NE(read("err.txt").find("line 2: track_buffer must be a non-negative integer"),
            std::string::npos)
      << read("err.txt");
  EXPECT_EQ(run("track --detections " + path("det.txt") + " --tracker deepsort"), 2);
  EXPECT_EQ(run("track --detections " + path("det.txt") + " --model m.onnx"), 2);
  EXPECT_EQ(run("track"), 2);
}

TEST_F(CliTrack, TracksDetectionsAndEvaluatesThem) {
  // One object moving right; its ground truth is the same boxes with ID 7.
  std::string det, gt;
  for (int f = 1; f <= 20; ++f) {
    const std::string box = std::to_string(10 + 3 * f) + ",50,40,40";
    det += std::to_string(f) + ",-1," + box + ",0.9,-1,-1,-1\n";
    gt += std::to_string(f) + ",7," + box + ",1,-1,-1,-1\n";
  }
  write("det.txt", det);
  write("gt.txt", gt);
  ASSERT_EQ(
      run("track --detections " + path("det.txt") + " --tracker bytetrack -o " + path("pred.txt")),
      0)
      << read("err.txt");
  const std::string pred = read("pred.txt");
  EXPECT_EQ(std::count(pred.begin(), pred.end(), '\n'), 20);
  EXPECT_EQ(pred.substr(0, pred.find('\n')), "1,1,13.00,50.00,40.00,40.00,0.9,-1,-1,-1");
  ASSERT_EQ(run("eval track --gt " + path("gt.txt") + " --pred " + path("pred.txt")), 0);
  EXPECT_NE(read("out.txt").find("MOTA  1.000  IDF1  1.000  HOTA 1.000  IDSW    0"),
            std::string::npos)
      << read("out.txt");
  EXPECT_EQ(run("eval track --gt " + path("missing.txt") + " --pred " + path("pred.txt")), 3);
}

// YOLOv8n on a short pan over the Ultralytics bus photo: the people and the bus keep their IDs.
TEST_F(CliTrack, ModelOnVideoKeepsIds) {
  const std::string shared = CAMRULER_SHARED_DIR;
  const std::string model = shared + "/models/yolov8n-coco-opset12.onnx";
  const std::string photo = shared + "/data/bus.jpg";
  if (!fs::exists(model) || !fs::exists(photo))
    GTEST_SKIP() << "../shared/models/yolov8n-coco-opset12.onnx or ../shared/data/bus.jpg absent";
  const cv::Mat bus = cv::imread(photo);
  ASSERT_GE(bus.cols, 520);
  ASSERT_GE(bus.rows, 680);
  {
    cv::VideoWriter w(path("pan.avi"), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30,
                      cv::Size(480, 640));
    ASSERT_TRUE(w.isOpened());
    for (int f = 0; f < 10; ++f) w.write(bus(cv::Rect(10 + 3 * f, 20 + 2 * f, 480, 640)).clone());
  }
  ASSERT_EQ(run("track " + path("pan.avi") + " --model " + model + " -o " + path("t.txt") +
                " --annotated " + path("annotated.avi")),
            0)
      << read("err.txt");
  EXPECT_TRUE(fs::file_size(path("annotated.avi")) > 0);
  std::map<int, std::set<int>> frames_of_id;
  std::istringstream lines(read("t.txt"));
  std::string line;
  while (std::getline(lines, line)) {
    int frame = 0, id = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%d,%d,", &frame, &id), 2) << line;
    frames_of_id[id].insert(frame);
  }
  int everywhere = 0;
  for (const auto& [id, frames] : frames_of_id) everywhere += frames.size() == 10;
  EXPECT_GE(everywhere, 3) << "at least the bus and two people tracked in all 10 frames";
}

}  // namespace
