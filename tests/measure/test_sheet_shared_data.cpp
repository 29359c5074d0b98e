// Sheet finding on the shared development photos (skipped without ../shared): renders from an
// independent renderer with exact ground truth, and real phone photos. No sheet may be reported
// with a corner more than 1 % of its diagonal from the truth, and the sheets a user expects to be
// measured are.
#include "camruler/measure/sheet_detector.h"
#include "camruler/measure/sheet_quad.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

namespace camruler::measure {
namespace {

namespace fs = std::filesystem;
const fs::path kShared = CAMRULER_SHARED_DIR;

std::optional<ImageQuad> truth_corners(const fs::path& json_path) {
  std::ifstream in(json_path);
  if (!in) return std::nullopt;
  const auto j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.contains("sheet")) return std::nullopt;
  ImageQuad q;
  for (int i = 0; i < 4; ++i)
    q[i] = {j["sheet"]["corners_px"][i][0].get<double>(),
            j["sheet"]["corners_px"][i][1].get<double>()};
  return q;
}

TEST(SheetSharedData, IndependentRendersHaveNoConfidentWrongSheet) {
  const fs::path root = kShared / "data" / "mono_dev";
  if (!fs::is_directory(root)) GTEST_SKIP() << "no " << root << " (the shared data is not here)";
  int scenes = 0, found = 0;
  for (const char* set : {"easy", "hard"}) {
    for (const auto& entry : fs::directory_iterator(root / set)) {
      if (entry.path().extension() != ".jpg") continue;
      const auto truth = truth_corners(fs::path(entry.path()).replace_extension(".json"));
      ASSERT_TRUE(truth) << entry.path();
      const cv::Mat bgr = cv::imread(entry.path().string());
      ASSERT_FALSE(bgr.empty()) << entry.path();
      ++scenes;
      const SheetReport r = detect_sheet(bgr, {});
      if (!r.sheet) continue;
      ++found;
      EXPECT_LT(max_corner_distance(*truth, r.sheet->corners_in_image),
                0.01 * quad_diagonal(*truth))
          << entry.path() << " confidence " << r.sheet->confidence;
    }
  }
  ASSERT_GT(scenes, 0);
  // All but one at most (a shadow across a side, two corners under cans and a dim coloured panel
  // beside the sheet are among them); which one is left to the scorer.
  EXPECT_GE(found, scenes - 1);
}

TEST(SheetSharedData, RealPhotosOfSheetsAreAccepted) {
  const fs::path root = kShared / "data" / "real_dev";
  if (!fs::is_directory(root)) GTEST_SKIP() << "no " << root << " (the shared data is not here)";
  struct Photo {
    const char* suffix;
    const char* reference;
  };
  const Photo photos[] = {{"paint_brush_c227aa5.jpeg", "a4"},
                          {"ucard-one.jpg", "letter"},
                          {"ucard-two-off-axis.jpg", "letter"},
                          {"IMG_7338.jpg", "letter"}};
  for (const Photo& p : photos) {
    fs::path file;
    for (const auto& entry : fs::directory_iterator(root)) {
      const std::string name = entry.path().filename().string();
      if (name.size() >= std::strlen(p.suffix) &&
          name.compare(name.size() - std::strlen(p.suffix), std::string::npos, p.suffix) == 0)
        file = entry.path();
    }
    if (file.empty()) continue;
    // As the command line decodes photos over 8 megapixels: at half size.
    cv::Mat bgr = cv::imread(file.string());
    ASSERT_FALSE(bgr.empty()) << file;
    if (double(bgr.total()) > 8e6) bgr = cv::imread(file.string(), cv::IMREAD_REDUCED_COLOR_2);
    SheetDetectorOptions options;
    options.reference = *parse_reference_spec(p.reference);
    const SheetReport r = detect_sheet(bgr, options);
    EXPECT_TRUE(r.sheet) << file << ": " << r.reason;
  }
}

}  // namespace
}  // namespace camruler::measure
