#include "camruler/eval/locate_score.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace camruler::eval {

CentreError centre_error(const cv::Point2d& got, const cv::Point2d& want) {
  const cv::Point2d d = got - want;
  return {std::abs(d.x), std::abs(d.y), std::hypot(d.x, d.y)};
}

void ErrorSum::add(const CentreError& e) {
  dx += e.dx, dy += e.dy, err += e.err, worst = std::max(worst, e.err), ++n;
}

double ErrorSum::mean_error() const {
  return n ? err / n : std::numeric_limits<double>::quiet_NaN();
}

namespace {

cv::Point2d best_centre(const plane::LocatedObject& ob) {
  return ob.cuboid ? ob.cuboid->center_in_plane
                   : ob.corrected_center_mm.value_or(ob.naive_center_mm);
}

BoxScore score_match(const plane::LocatedObject& ob, const TrueBox& truth) {
  BoxScore s;
  const cv::Point2d want = truth.center_mm;
  s.reliable = ob.reliable;
  s.naive = centre_error(ob.naive_center_mm, want);
  s.ratio = centre_error(ob.ratio_center_mm, want);
  if (ob.uniform_shift_center_mm) s.uniform = centre_error(*ob.uniform_shift_center_mm, want);
  if (ob.corrected_pose_center_mm) s.pose = centre_error(*ob.corrected_pose_center_mm, want);
  if (ob.cuboid) {
    s.cuboid = centre_error(ob.cuboid->center_in_plane, want);
    const double dl = std::abs(ob.cuboid->length_mm - std::max(truth.length_mm, truth.width_mm));
    const double dw = std::abs(ob.cuboid->width_mm - std::min(truth.length_mm, truth.width_mm));
    s.size = CentreError{dl, dw, 0.5 * (dl + dw)};
    s.height_error_mm = std::abs(ob.cuboid->height_mm - truth.height_mm);
  }
  return s;
}

}  // namespace

LocateSceneScore score_locate_scene(const plane::LocateReport& report,
                                    const std::vector<TrueBox>& truths, double match_radius_mm) {
  LocateSceneScore score;
  std::vector<bool> used(report.objects.size(), false);
  for (const TrueBox& truth : truths) {
    int match = -1;
    double best = match_radius_mm;
    for (size_t o = 0; o < report.objects.size(); ++o) {
      const double d = cv::norm(best_centre(report.objects[o]) - truth.center_mm);
      if (!used[o] && d < best) best = d, match = int(o);
    }
    if (match < 0) {
      score.boxes.push_back({});
      continue;
    }
    used[size_t(match)] = true;
    BoxScore s = score_match(report.objects[size_t(match)], truth);
    s.object = match;
    score.boxes.push_back(s);
  }
  for (size_t o = 0; o < used.size(); ++o)
    if (!used[o]) score.spurious.push_back(int(o));
  return score;
}

void LocateTally::add(const LocateSceneScore& score, const std::vector<TrueBox>& boxes,
                      const plane::LocateReport& report) {
  ++scenes;
  locate_ms += report.timings.total_ms;
  spurious += int(score.spurious.size());
  for (size_t t = 0; t < boxes.size() && t < score.boxes.size(); ++t) {
    const TrueBox& truth = boxes[t];
    const BoxScore& s = score.boxes[t];
    ++truths;
    truths_off += !truth.on_board;
    if (s.object < 0) {
      ++missed;
      continue;
    }
    if (!s.reliable) ++unreliable;
    naive.add(s.naive);
    ratio.add(s.ratio);
    if (s.uniform) {
      corrected.add(*s.uniform);
      if (s.reliable) corrected_reliable.add(*s.uniform);
    }
    if (s.pose) {
      corrected_pose.add(*s.pose);
      (truth.on_board ? pose_on : pose_off).add(*s.pose);
      if (s.reliable) pose_reliable.add(*s.pose);
    }
    if (s.cuboid) {
      cuboid.add(*s.cuboid);
      (truth.on_board ? cuboid_on : cuboid_off).add(*s.cuboid);
      if (s.reliable) cuboid_reliable.add(*s.cuboid);
      size_err.add(*s.size);
      height_err.add({*s.height_error_mm, 0, *s.height_error_mm});
    }
  }
}

}  // namespace camruler::eval
