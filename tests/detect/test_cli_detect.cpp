// The camruler program's detect commands, end to end (skipped when the program or ../shared is
// absent): output, JSON, and the documented exit codes for user mistakes.
#include "cli_run.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace {

using camruler::detect::CliRun;
using camruler::detect::run_camruler;

namespace fs = std::filesystem;
const std::string kShared = CAMRULER_SHARED_DIR;
const std::string kModel = kShared + "/models/yolov8n-coco-opset17.onnx";

class CliDetect : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(CAMRULER_BINARY)) GTEST_SKIP() << "the camruler program is not built";
    if (!fs::exists(kModel)) GTEST_SKIP() << "../shared/models is absent: CLI detect tests skipped";
  }
};

TEST_F(CliDetect, PrintsJsonDetections) {
  const CliRun r =
      run_camruler("detect '" + kShared + "/data/bus.jpg' --model '" + kModel + "' --json -");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  ASSERT_EQ(j["images"].size(), 1u);
  EXPECT_EQ(j["images"][0]["detections"].size(), 5u);
  EXPECT_EQ(j["images"][0]["detections"][0]["class"], "person");
}

TEST_F(CliDetect, UserMistakesGetASentenceAndACode) {
  const std::string bad = ::testing::TempDir() + "camruler_not_a_model.onnx";
  std::ofstream(bad) << "not a model";
  CliRun r = run_camruler("detect '" + kShared + "/data/bus.jpg' --model '" + bad + "'");
  EXPECT_EQ(r.code, 6) << r.output;  // kExitModel
  EXPECT_NE(r.output.find("not an ONNX model"), std::string::npos) << r.output;
  r = run_camruler("detect /nonexistent.jpg --model '" + kModel + "'");
  EXPECT_EQ(r.code, 3) << r.output;  // kExitInput
  r = run_camruler("detect '" + kShared + "/data/bus.jpg' --model '" + kModel + "' --imgsz 100");
  EXPECT_EQ(r.code, 2) << r.output;  // kExitUsage
  EXPECT_NE(r.output.find("multiple"), std::string::npos) << r.output;
  r = run_camruler("model info '" + kModel + "'");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("head-cut"), std::string::npos) << r.output;
}

}  // namespace
