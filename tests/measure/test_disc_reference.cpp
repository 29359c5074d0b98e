// Disc (coin) references: scale only. Generated scenes seen within 5 degrees of straight down.
#include "camruler/measure/disc_reference.h"
#include "camruler/synth/scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace camruler::measure {
namespace {

constexpr double kCoinMm = 24.26;  // US quarter

synth::SceneSpec coin_scene(uint64_t seed) {
  synth::RandomSceneOptions o;
  o.reference = *parse_reference_spec("disc:24.26");
  o.min_tilt_deg = 0;
  o.max_tilt_deg = 5;
  o.lighting = synth::Lighting::kControlled;
  synth::SceneSpec spec = synth::random_scene(o, seed);
  // Other round objects tie with the coin and the leftmost would win (tested below): keep the
  // accuracy test about the measurement, not the convention.
  std::erase_if(spec.flat_objects, [](const synth::FlatObject& f) { return f.kind == "disc"; });
  return spec;
}

MeasureOptions coin_options() {
  MeasureOptions options;
  options.reference = *parse_reference_spec("disc:24.26");
  return options;
}

cv::Point2d disc_centre(const synth::SceneTruth& truth) {
  const auto& rim = truth.sheet_corners_in_image[0];
  return (rim[0] + rim[1] + rim[2] + rim[3]) * 0.25;
}

const ObjectMeasurement* nearest(const MeasureReport& r, const cv::Point2d& p, double max_px) {
  const ObjectMeasurement* best = nullptr;
  double best_d = max_px;
  for (const auto& o : r.objects)
    if (const double d = cv::norm(o.center_in_image - p); d < best_d) {
      best_d = d;
      best = &o;
    }
  return best;
}

// The coin is found in every scene and its diameter is exact to a fraction of a pixel. The
// objects do not all reach the 2 % target yet (see docs/CLI.md, "disc references"): acute
// triangle tips lose ~2 px each to blur, a wood seam touching a dark object can join it, and
// 5 degrees of tilt alone make up to ~3 % of scale change across the table. So this test bounds
// the median and the 80th percentile of the relative length/width errors and prints them.
TEST(DiscReference, CoinExactAndObjectsMostlyWithinTwoPercentAtSmallTilt) {
  int measured = 0, truths = 0;
  std::vector<double> errors;
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const synth::SceneSpec spec = coin_scene(seed);
    const synth::RenderedScene scene = synth::render_scene(spec);
    const MeasureReport report = measure_image(scene.bgr, coin_options());
    ASSERT_TRUE(report.ok()) << report.message;
    ASSERT_TRUE(report.sheet && report.sheet->is_disc);
    EXPECT_LT(cv::norm(report.sheet->disc_center_in_image - disc_centre(scene.truth)), 0.5);
    const auto& rim = scene.truth.sheet_corners_in_image[0];
    const double truth_diameter = std::max(cv::norm(rim[0] - rim[2]), cv::norm(rim[1] - rim[3]));
    EXPECT_NEAR(2 * report.sheet->disc_radius_px, truth_diameter, 0.3);
    EXPECT_NE(std::find(report.notes.begin(), report.notes.end(),
                        "disc reference: scale only, no perspective correction; hold the camera "
                        "square to the table"),
              report.notes.end());
    EXPECT_GT(report.sheet->confidence, 0.8);
    EXPECT_NEAR(report.sheet->sheet_from_image.local_scale({100, 100}), report.mm_per_px_at_center,
                1e-12);
    EXPECT_NEAR(report.mm_per_px_at_center, kCoinMm / truth_diameter,
                0.003 * kCoinMm / truth_diameter);
    for (const auto& t : scene.truth.objects) {
      ++truths;
      const auto* o =
          nearest(report, t.center_in_image, 0.3 * t.metrics.width_mm / report.mm_per_px_at_center);
      if (!o) continue;
      ++measured;
      errors.push_back(std::abs(o->metrics.length_mm / t.metrics.length_mm - 1));
      errors.push_back(std::abs(o->metrics.width_mm / t.metrics.width_mm - 1));
    }
  }
  EXPECT_GE(measured, 0.9 * truths);
  ASSERT_FALSE(errors.empty());
  std::sort(errors.begin(), errors.end());
  const double median = errors[errors.size() / 2], p80 = errors[errors.size() * 8 / 10];
  const size_t within2 =
      size_t(std::count_if(errors.begin(), errors.end(), [](double e) { return e < 0.02; }));
  std::printf(
      "disc reference: %d of %d objects found; |length, width error| median %.2f%%, 80th "
      "percentile %.2f%%, max %.2f%%, %zu of %zu within 2%%\n",
      measured, truths, 100 * median, 100 * p80, 100 * errors.back(), within2, errors.size());
  EXPECT_LT(median, 0.02);
  EXPECT_LT(p80, 0.04);
}

TEST(DiscReference, NoCoinIsNoReference) {
  synth::SceneSpec spec = coin_scene(3);
  spec.sheets.clear();
  ASSERT_FALSE(spec.flat_objects.empty());
  const MeasureReport report = measure_image(synth::render_scene(spec).bgr, coin_options());
  EXPECT_EQ(report.failure, MeasureFailure::kNoReference);
  EXPECT_FALSE(report.message.empty());
}

TEST(DiscReference, BareTableIsNoReference) {
  synth::SceneSpec spec = coin_scene(4);
  spec.sheets.clear();
  spec.flat_objects.clear();
  const MeasureReport report = measure_image(synth::render_scene(spec).bgr, coin_options());
  EXPECT_EQ(report.failure, MeasureFailure::kNoReference);
}

// A 30 mm disc 60 mm to the left of the 24.26 mm coin: similar in size, so without a position the
// reference is not guessed; @right takes the coin, @left the other disc.
TEST(DiscReference, SimilarDiscsNeedAPositionAndThePositionChoosesTheReference) {
  synth::SceneSpec spec = coin_scene(5);
  spec.flat_objects.clear();
  spec.texture_seed = 3;  // a table without a board seam near the second disc
  const cv::Point2d coin_world = spec.sheets[0].corner_in_world;
  const auto coin_px = *spec.camera.project({coin_world.x, coin_world.y, 0});
  cv::Point2d best;
  double best_x = 1e18;
  for (int k = 0; k < 8; ++k) {
    const double a = k * CV_PI / 4;
    const cv::Point2d w = coin_world + 60 * cv::Point2d(std::cos(a), std::sin(a));
    const auto p = spec.camera.project({w.x, w.y, 0});
    if (p && p->x < best_x) {
      best_x = p->x;
      best = w;
    }
  }
  ASSERT_LT(best_x, coin_px.x - 100);
  synth::FlatObject other;
  other.kind = "disc";
  for (int i = 0; i < 720; ++i) {
    const double t = 2 * CV_PI * i / 720;
    other.outline_in_world.push_back(best + 15 * cv::Point2d(std::cos(t), std::sin(t)));
  }
  spec.flat_objects.push_back(other);
  const cv::Mat bgr = synth::render_scene(spec).bgr;

  const MeasureReport unsure = measure_image(bgr, coin_options());
  EXPECT_EQ(unsure.failure, MeasureFailure::kAmbiguousReference);
  EXPECT_NE(unsure.message.find("disc:24.26@POSITION"), std::string::npos) << unsure.message;
  EXPECT_NE(unsure.message.find("@left"), std::string::npos) << unsure.message;
  EXPECT_EQ(unsure.discs_found.size(), 2u);

  MeasureOptions right = coin_options();
  right.reference = *parse_reference_spec("disc:24.26@right");
  const MeasureReport coin = measure_image(bgr, right);
  ASSERT_TRUE(coin.ok()) << coin.message;
  EXPECT_NEAR(coin.sheet->disc_center_in_image.x, coin_px.x, 1.0);
  ASSERT_EQ(coin.objects.size(), 1u);
  EXPECT_NEAR(coin.objects[0].metrics.length_mm, 30, 0.6);

  MeasureOptions left = coin_options();
  left.reference = *parse_reference_spec("disc:24.26@left");
  const MeasureReport wrong = measure_image(bgr, left);
  ASSERT_TRUE(wrong.ok()) << wrong.message;
  ASSERT_EQ(wrong.objects.size(), 1u);
  // The coin, measured with the 30 mm disc as the scale: 24.26 / 30 of its size.
  EXPECT_NEAR(wrong.objects[0].metrics.length_mm, kCoinMm * kCoinMm / 30, 0.5);

  MeasureOptions nowhere = coin_options();
  nowhere.reference = *parse_reference_spec("disc:24.26@3,3");
  const MeasureReport none = measure_image(bgr, nowhere);
  EXPECT_EQ(none.failure, MeasureFailure::kNoReference);
  EXPECT_NE(none.message.find("no disc lies at 3,3"), std::string::npos) << none.message;
}

// The choice itself, on exact candidates (an 800 x 600 image).
TEST(ChooseReferenceDisc, PositionsSizesAndTies) {
  const cv::Size size(800, 600);
  const std::vector<DiscCandidate> discs{
      {{100, 100}, 60}, {{700, 120}, 80}, {{400, 500}, 62}, {{110, 450}, 61}};
  const auto pick = [&](const char* spec) {
    return choose_reference_disc(discs, *parse_reference_spec(spec), size);
  };
  EXPECT_EQ(pick("disc:20@right").index, 1u);
  EXPECT_EQ(pick("disc:20@bottom").index, 2u);
  EXPECT_EQ(pick("disc:20@top-left").index, 0u);
  EXPECT_EQ(pick("disc:20@bottom-left").index, 3u);
  EXPECT_EQ(pick("disc:20@top-right").index, 1u);
  EXPECT_EQ(pick("disc:20@largest").index, 1u);
  EXPECT_EQ(pick("disc:20@405,480").index, 2u);
  // Two discs 10 px apart in x: @left cannot tell them apart; 60 vs 61 px: nor can @smallest.
  const DiscChoice left = pick("disc:20@left");
  EXPECT_FALSE(left.index);
  EXPECT_EQ(left.failure, MeasureFailure::kAmbiguousReference);
  EXPECT_NE(left.message.find("@left does not single out one disc"), std::string::npos);
  EXPECT_FALSE(pick("disc:20@smallest").index);
  const DiscChoice any = pick("disc:20");
  EXPECT_EQ(any.failure, MeasureFailure::kAmbiguousReference);
  EXPECT_NE(any.message.find("4 discs of similar size"), std::string::npos) << any.message;
  EXPECT_NE(any.message.find("@right or @top-right or @largest (700,120)"), std::string::npos)
      << any.message;
  // Positions in messages are in the photo's pixels (here a half-size decode).
  const DiscChoice half = choose_reference_disc(discs, *parse_reference_spec("disc:20"), size, 2.0);
  EXPECT_NE(half.message.find("(1400,240)"), std::string::npos) << half.message;
  // One disc: it; two of clearly different sizes: the leftmost, with a note.
  EXPECT_EQ(choose_reference_disc({discs[1]}, *parse_reference_spec("disc:20"), size).index, 0u);
  const DiscChoice apart = choose_reference_disc({{{600, 300}, 50}, {{200, 300}, 200}},
                                                 *parse_reference_spec("disc:20"), size);
  EXPECT_EQ(apart.index, 1u);
  EXPECT_NE(apart.note.find("leftmost"), std::string::npos);
  EXPECT_EQ(choose_reference_disc({}, *parse_reference_spec("disc:20"), size).failure,
            MeasureFailure::kNoReference);
}

TEST(DiscReference, RoundnessScoresSeparateCirclesFromOctagonsAndEllipses) {
  auto poly = [](int n, double ax, double by) {
    std::vector<cv::Point2d> p;
    for (int i = 0; i < n; ++i) {
      const double t = 2 * CV_PI * i / n;
      p.emplace_back(300 + ax * std::cos(t), 200 + by * std::sin(t));
    }
    return p;
  };
  EXPECT_TRUE(score_roundness(poly(400, 50, 50)).passes_circle_gate);
  EXPECT_TRUE(score_roundness(poly(400, 50, 48)).passes_circle_gate);  // ~16 degrees of tilt
  // A regular octagon of radius 50 px, 40 outline points per side (as a traced contour has).
  std::vector<cv::Point2d> octagon;
  const auto corners = poly(8, 50, 50);
  for (int i = 0; i < 8; ++i)
    for (int k = 0; k < 40; ++k)
      octagon.push_back(corners[i] + (corners[(i + 1) % 8] - corners[i]) * (k / 40.0));
  EXPECT_FALSE(score_roundness(octagon).passes_circle_gate);
  EXPECT_FALSE(score_roundness(poly(400, 50, 40)).passes_circle_gate);
  EXPECT_GT(score_roundness(poly(400, 50, 50)).circularity, 0.99);
}

}  // namespace
}  // namespace camruler::measure
