// A rectangle of known aspect seen in perspective: the focal length it implies, its corner
// numbering, and quadrilaterals no plausible camera sees as that rectangle.
#include "camruler/core/plane_homography.h"
#include "camruler/core/rectangle_in_perspective.h"
#include "camruler/measure/sheet_orientation.h"
#include "sheet_test_geometry.h"

#include <gtest/gtest.h>

#include <cmath>

namespace camruler::measure {
namespace {

constexpr double kA4 = 297.0 / 210.0;
const cv::Size kImage(1600, 1200);

using testing::project_rectangle;

std::optional<RectangleInPerspective> fit(const ImageQuad& q, double aspect) {
  const ImageQuad unit{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
  auto H = PlaneHomography::from_points(unit, q);
  if (!H) return std::nullopt;
  return fit_rectangle_in_perspective(H->matrix(), {kImage.width / 2.0, kImage.height / 2.0},
                                      aspect, 0.35 * 1600, 4.0 * 1600);
}

TEST(RectangleInPerspective, ATiltedA4ImpliesItsCamerasFocalLength) {
  for (double tilt : {25.0, 40.0, 55.0}) {
    auto r = fit(project_rectangle(210, 297, 1400, tilt, 20), kA4);
    ASSERT_TRUE(r);
    EXPECT_LT(r->error, 1e-3) << tilt;
    EXPECT_NEAR(r->focal_px, 1400, 1400 * 0.01) << tilt;
  }
}

TEST(RectangleInPerspective, ASquareIsNotAnA4AtAnyPlausibleFocalLength) {
  auto r = fit(project_rectangle(200, 200, 1400, 35, 10), kA4);
  ASSERT_TRUE(r);
  EXPECT_GT(r->error, 0.1);
  // Straight down the aspect is that of the image: a square stays a square.
  auto top = fit(project_rectangle(200, 200, 1400, 0, 10), kA4);
  ASSERT_TRUE(top);
  EXPECT_NEAR(top->aspect_error, std::log(kA4), 1e-6);
}

TEST(RectangleInPerspective, AShapeThatNeedsAnImpossibleLensIsRejected) {
  // An A4 seen through a 100 px focal length (a fisheye's field of view, no phone camera) at a
  // strong tilt: within the plausible focal range no rectangle of A4's proportions fits.
  auto r = fit(project_rectangle(210, 297, 150, 60, 0), kA4);
  ASSERT_TRUE(r);
  EXPECT_GT(r->error, 0.1);
}

TEST(SheetOrientation, CornersRunShortSideFirstEvenWhenForeshorteningLies) {
  // At 60 degrees the long side, running away from the camera, looks shorter than the short one.
  // project_rectangle's corners 0-1 and 2-3 are the 210 mm sides (before clockwise ordering).
  const ImageQuad q = project_rectangle(210, 297, 1400, 60, 12);
  ASSERT_GT(quad_signed_area(q), 0);
  ASSERT_LT(cv::norm(q[2] - q[1]), cv::norm(q[1] - q[0]));
  auto o = orient_sheet(q, kA4, kImage);
  ASSERT_TRUE(o);
  ASSERT_TRUE(o->focal_px) << o->fit.focal_px << " " << o->fit.error;
  EXPECT_NEAR(*o->focal_px, 1400, 14);
  // The long side in the image's apparent terms is 1-2; the sheet's short side must be 0-1 of q
  // or 2-3, whichever numbering starts nearer the image's top-left.
  const cv::Point2d short_a = o->corners[0], short_b = o->corners[1];
  const bool first_pair =
      (short_a == q[0] && short_b == q[1]) || (short_a == q[2] && short_b == q[3]);
  const bool reversed =
      (short_a == q[1] && short_b == q[0]) || (short_a == q[3] && short_b == q[2]);
  EXPECT_TRUE(first_pair || reversed);
}

}  // namespace
}  // namespace camruler::measure
