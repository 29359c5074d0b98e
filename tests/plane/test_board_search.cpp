// The board search's fallbacks: where the first finder fails on the reduced copy, the other
// finders and the full-resolution image find the board (generated work-plane scenes with the
// failure put in on purpose), and on the independent renders of ../shared/data/plane_dev.
#include "camruler/plane/board_calibration.h"
#include "camruler/plane/board_search.h"
#include "camruler/synth/workplane_scene.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace camruler::plane {
namespace {

BoardSpec board_of(const synth::WorkplaneSceneSpec& spec) {
  return {spec.board_squares_x - 1, spec.board_squares_y - 1, spec.square_mm};
}

// Largest distance from a true extreme corner to the nearest found corner (px): the grid's
// order may differ from the generator's, the corners may not.
double worst_extreme_corner_error(const std::vector<cv::Point2f>& found,
                                  const synth::WorkplaneScene& scene) {
  double worst = 0;
  for (const cv::Point2d& truth : scene.grid_corners_in_image) {
    double nearest = 1e9;
    for (const cv::Point2f& p : found)
      nearest = std::min(nearest, cv::norm(cv::Point2d(p) - truth));
    worst = std::max(worst, nearest);
  }
  return worst;
}

// A specular highlight on the board's centre: a bright Gaussian spot added to every channel,
// which washes the dark squares under it out to grey.
cv::Mat with_highlight(const synth::WorkplaneScene& scene, double peak_levels, double radius_frac) {
  cv::Point2d centre(0, 0);
  for (const cv::Point2d& p : scene.grid_corners_in_image) centre += 0.25 * p;
  const double radius =
      radius_frac * cv::norm(scene.grid_corners_in_image[0] - scene.grid_corners_in_image[2]);
  cv::Mat out;
  scene.bgr.convertTo(out, CV_32FC3);
  for (int y = 0; y < out.rows; ++y)
    for (int x = 0; x < out.cols; ++x) {
      const double d2 = (x - centre.x) * (x - centre.x) + (y - centre.y) * (y - centre.y);
      const float add = float(peak_levels * std::exp(-d2 / (2 * radius * radius)));
      out.at<cv::Vec3f>(y, x) += cv::Vec3f(add, add, add);
    }
  out.convertTo(out, CV_8UC3);
  return out;
}

synth::RandomWorkplaneOptions scene_options() {
  synth::RandomWorkplaneOptions o;
  o.width = 1280, o.height = 960, o.f_px = 1300;
  return o;
}

TEST(BoardSearch, UnderAHighlightTheClassicFinderTakesOverFromSB) {
  for (uint64_t seed : {21u, 23u, 24u}) {
    SCOPED_TRACE(seed);
    const auto spec = synth::random_workplane_scene(scene_options(), seed);
    const auto scene = synth::render_workplane(spec, false);
    const cv::Mat glare = with_highlight(scene, 190, 0.18);
    const BoardSpec board = board_of(spec);
    // The failure this test is about: SB alone does not find the board under the highlight.
    ASSERT_FALSE(find_board_corners(glare, board, BoardFinder::kOpenCvSB, 1280));
    BoardSearchOptions only_first;
    only_first.fall_back = false;
    EXPECT_FALSE(search_board(glare, board, only_first).corners);

    const BoardSearch search = search_board(glare, board, {});
    ASSERT_TRUE(search.corners);
    EXPECT_EQ(search.finder, BoardFinder::kOpenCvClassic);
    ASSERT_GE(search.attempts.size(), 2u);
    EXPECT_FALSE(search.attempts.front().found);
    EXPECT_TRUE(search.attempts.back().found);
    EXPECT_LT(worst_extreme_corner_error(*search.corners, scene), 0.5);
  }
}

TEST(BoardSearch, WhereTheReducedCopyIsTooCoarseTheFullResolutionFindsTheBoard) {
  for (uint64_t seed : {21u, 23u}) {
    SCOPED_TRACE(seed);
    const auto spec = synth::random_workplane_scene(scene_options(), seed);
    const auto scene = synth::render_workplane(spec, false);
    const BoardSpec board = board_of(spec);
    BoardSearchOptions options;
    options.search_max_side_px = 120;  // squares of a few pixels: too small for any finder
    for (BoardFinder f : {BoardFinder::kOpenCvSB, BoardFinder::kOpenCvClassic})
      ASSERT_FALSE(find_board_corners(scene.bgr, board, f, options.search_max_side_px));
    const BoardSearch search = search_board(scene.bgr, board, options);
    ASSERT_TRUE(search.corners);
    EXPECT_EQ(search.searched_side_px, scene.bgr.cols);
    EXPECT_LT(worst_extreme_corner_error(*search.corners, scene), 0.5);
  }
}

TEST(BoardSearch, WithoutABoardEveryStepIsTriedOnceAndNoneFinds) {
  const cv::Mat blank(600, 800, CV_8UC3, cv::Scalar(90, 110, 130));
  BoardSearchOptions options;
  options.search_max_side_px = 400;
  const BoardSearch search = search_board(blank, {8, 6, 25}, options);
  EXPECT_FALSE(search.corners);
  // SB and classic on the reduced copy, SB at full resolution, the Hough finder.
  ASSERT_EQ(search.attempts.size(), 4u);
  for (size_t i = 0; i < search.attempts.size(); ++i)
    for (size_t j = i + 1; j < search.attempts.size(); ++j)
      EXPECT_FALSE(search.attempts[i].finder == search.attempts[j].finder &&
                   search.attempts[i].searched_side_px == search.attempts[j].searched_side_px);
  // Exhaustive: the classic finder at full resolution too.
  options.exhaustive = true;
  const BoardSearch exhaustive = search_board(blank, {8, 6, 25}, options);
  ASSERT_EQ(exhaustive.attempts.size(), 5u);
  EXPECT_EQ(exhaustive.attempts.back().finder, BoardFinder::kOpenCvClassic);
  EXPECT_EQ(exhaustive.attempts.back().searched_side_px, blank.cols);
  // Images larger than full_max_side_px are searched at that size, not whole.
  options.full_max_side_px = 600;
  EXPECT_EQ(search_board(blank, {8, 6, 25}, options).attempts.back().searched_side_px, 600);
  // An image no larger than the reduced copy has no separate full-resolution steps.
  EXPECT_EQ(search_board(blank, {8, 6, 25}, {}).attempts.size(), 3u);
}

TEST(BoardCalibration, ReportsTheFinderThatFoundTheBoard) {
  const auto spec = synth::random_workplane_scene(scene_options(), 21);
  const auto scene = synth::render_workplane(spec, false);
  const auto report = calibrate_board(with_highlight(scene, 190, 0.18), board_of(spec), {});
  ASSERT_TRUE(report.calibration) << report.reason;
  EXPECT_EQ(report.calibration->finder, "classic");
  BoardCalibrationOptions no_fallback;
  no_fallback.fall_back = false;
  const auto alone = calibrate_board(with_highlight(scene, 190, 0.18), board_of(spec), no_fallback);
  EXPECT_FALSE(alone.calibration);
  EXPECT_NE(alone.reason.find("tried sb at 1280 px"), std::string::npos) << alone.reason;
}

// The independent renderer's cells: a 10x7 board on a white mat, on dark or textured tables,
// some under a highlight. Every empty cell's board is found, each corner within half a pixel.
TEST(BoardSearchPlaneDev, EveryEmptyCellsBoardIsFound) {
  const std::filesystem::path dir = std::filesystem::path(CAMRULER_SHARED_DIR) / "data/plane_dev";
  if (!std::filesystem::exists(dir / "0000.json"))
    GTEST_SKIP() << "../shared/data/plane_dev is absent: the independent renders are not here";
  int cells = 0;
  for (int index = 0; index < 100; ++index) {
    char name[16];
    std::snprintf(name, sizeof name, "%04d", index);
    const auto truth_path = dir / (std::string(name) + ".json");
    if (!std::filesystem::exists(truth_path)) break;
    SCOPED_TRACE(name);
    ++cells;
    const nlohmann::json truth = nlohmann::json::parse(std::ifstream(truth_path));
    const auto& b = truth.at("board");
    const BoardSpec board{b.at("inner_corners").at(0).get<int>(),
                          b.at("inner_corners").at(1).get<int>(), b.at("square_mm").get<double>()};
    const cv::Mat empty = cv::imread((dir / (std::string(name) + "_empty.jpg")).string());
    ASSERT_FALSE(empty.empty());
    const auto report = calibrate_board(empty, board, {});
    ASSERT_TRUE(report.calibration) << report.reason;
    double worst = 0;
    for (const auto& t : b.at("corners_px")) {
      const cv::Point2d want(t.at(0).get<double>(), t.at(1).get<double>());
      double nearest = 1e9;
      for (const cv::Point2d& p : report.calibration->corners_in_image)
        nearest = std::min(nearest, cv::norm(p - want));
      worst = std::max(worst, nearest);
    }
    EXPECT_LT(worst, 0.5);
  }
  EXPECT_GE(cells, 1);
}

}  // namespace
}  // namespace camruler::plane
