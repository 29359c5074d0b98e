#include "camruler/measure/sheet_orientation.h"

#include "camruler/core/camera_from_homography.h"
#include "camruler/core/plane_homography.h"

#include <algorithm>
#include <cmath>

namespace camruler::measure {

std::optional<OrientedSheet> orient_sheet(const ImageQuad& quad, double aspect,
                                          const cv::Size& image_size) {
  const ImageQuad unit{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
  const auto image_from_unit = PlaneHomography::from_points(unit, quad);
  if (!image_from_unit) return std::nullopt;
  const cv::Point2d principal(image_size.width / 2.0, image_size.height / 2.0);
  const double max_side = std::max(image_size.width, image_size.height);
  auto fit = fit_rectangle_in_perspective(image_from_unit->matrix(), principal, aspect,
                                          kMinFocalPerSide * max_side, kMaxFocalPerSide * max_side);
  if (!fit) return std::nullopt;
  OrientedSheet out;
  out.fit = *fit;
  // The implied focal length is reported only where it is defined, plausible and explains the
  // reference's proportions (near-degenerate views give it from noise).
  out.focal_px = focal_from_homography(image_from_unit->matrix(), principal);
  if (out.focal_px &&
      (*out.focal_px < kMinFocalPerSide * max_side || *out.focal_px > kMaxFocalPerSide * max_side ||
       std::abs(*out.focal_px / fit->focal_px - 1) > 0.2 || fit->error > 0.1))
    out.focal_px.reset();
  // axis_ratio > 1: side 0-3 is long, so the order q0 q1 q2 q3 already runs short side first.
  int start = fit->axis_ratio >= 1.0 ? 0 : 1;
  // Of the two numberings that start on a short side, take the one whose corner 0 is nearest
  // the image's top-left, so that the sheet frame is upright in the picture when possible.
  auto score = [&](int s) { return quad[s % 4].x + quad[s % 4].y; };
  if (score(start + 2) < score(start)) start += 2;
  for (int i = 0; i < 4; ++i) out.corners[i] = quad[(start + i) % 4];
  return out;
}

}  // namespace camruler::measure
