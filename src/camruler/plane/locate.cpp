#include "camruler/plane/locate.h"

#include "camruler/plane/background_check.h"
#include "camruler/plane/edge_shift.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>

namespace camruler::plane {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

cv::Point2d centroid(const cv::Mat& mask, const cv::Point& offset) {
  const cv::Moments m = cv::moments(mask, true);
  if (m.m00 <= 0) return cv::Point2d(offset);
  return {offset.x + m.m10 / m.m00, offset.y + m.m01 / m.m00};
}

// Area centroid of a polygon (shoelace); the mean of its points if degenerate.
cv::Point2d polygon_centroid(const std::vector<cv::Point2d>& poly) {
  double a = 0, cx = 0, cy = 0;
  for (size_t k = 0; k < poly.size(); ++k) {
    const cv::Point2d& p = poly[k];
    const cv::Point2d& q = poly[(k + 1) % poly.size()];
    const double c = p.x * q.y - q.x * p.y;
    a += c, cx += (p.x + q.x) * c, cy += (p.y + q.y) * c;
  }
  if (std::abs(a) < 1e-12) {
    cv::Point2d m(0, 0);
    for (const auto& p : poly) m += p;
    return m * (1.0 / std::max<size_t>(1, poly.size()));
  }
  return {cx / (3 * a), cy / (3 * a)};
}

std::vector<cv::Point> outline(const cv::Mat& mask, const cv::Point& offset) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  if (contours.empty()) return {};
  size_t best = 0;
  for (size_t k = 1; k < contours.size(); ++k)
    if (contours[k].size() > contours[best].size()) best = k;
  for (cv::Point& p : contours[best]) p += offset;
  return contours[best];
}

// Footprint guess: the top face's outline brought down onto the plane from height h.
std::optional<Cuboid> footprint_start(const PlaneCalibration& cal,
                                      const std::vector<cv::Point>& top, double h) {
  std::vector<cv::Point2f> on_plane;
  for (const cv::Point& p : top) {
    const auto q = plane_point_at_height(cal, cv::Point2d(p), h);
    if (!q) return std::nullopt;
    on_plane.emplace_back(float(q->x), float(q->y));
  }
  if (on_plane.size() < 5) return std::nullopt;
  const cv::RotatedRect r = cv::minAreaRect(on_plane);
  Cuboid c;
  c.center_in_plane = r.center;
  c.length_mm = std::max(1.0f, r.size.width);
  c.width_mm = std::max(1.0f, r.size.height);
  c.yaw_rad = r.angle * CV_PI / 180.0;
  c.height_mm = h;
  return c;
}

}  // namespace

std::optional<cv::Point2d> plane_point_at_height(const PlaneCalibration& cal,
                                                 const cv::Point2d& pixel, double height_mm) {
  if (!cal.pose) return std::nullopt;
  const CameraPose& pose = *cal.pose;
  cv::Point2d px = pixel;
  if (!pose.intrinsics.distortion.empty()) {
    std::vector<cv::Point2d> in{pixel}, out;
    cv::undistortPoints(in, out, cv::Mat(pose.intrinsics.camera_matrix), pose.intrinsics.distortion,
                        cv::noArray(), cv::Mat(pose.intrinsics.camera_matrix));
    px = out[0];
  }
  const cv::Matx33d rt = pose.cam_from_plane.rotation.t();
  const cv::Vec3d ray = rt * (pose.intrinsics.camera_matrix.inv() * cv::Vec3d(px.x, px.y, 1));
  const cv::Vec3d eye = -(rt * pose.cam_from_plane.translation);
  const double z = cal.up_sign * height_mm;
  if (std::abs(ray[2]) < 1e-12) return std::nullopt;
  const double t = (z - eye[2]) / ray[2];
  if (t <= 0) return std::nullopt;
  return cv::Point2d(eye[0] + t * ray[0], eye[1] + t * ray[1]);
}

std::optional<double> height_from_vertical(const PlaneCalibration& cal,
                                           const cv::Point2d& bottom_px,
                                           const cv::Point2d& top_px) {
  if (!cal.pose) return std::nullopt;
  const auto ground = plane_point_at_height(cal, bottom_px, 0);
  if (!ground) return std::nullopt;
  cv::Point2d top = top_px;
  const CameraPose& pose = *cal.pose;
  if (!pose.intrinsics.distortion.empty()) {
    std::vector<cv::Point2d> in{top_px}, out;
    cv::undistortPoints(in, out, cv::Mat(pose.intrinsics.camera_matrix), pose.intrinsics.distortion,
                        cv::noArray(), cv::Mat(pose.intrinsics.camera_matrix));
    top = out[0];
  }
  // Image of (ground, h) is (A + h B) / (a + h b) in homogeneous terms; top (a + h b) = A + h B
  // is linear in h.
  const cv::Matx33d& k = pose.intrinsics.camera_matrix;
  const cv::Vec3d base = k * (pose.cam_from_plane.rotation * cv::Vec3d(ground->x, ground->y, 0) +
                              pose.cam_from_plane.translation);
  const cv::Vec3d dir = k * (pose.cam_from_plane.rotation * cv::Vec3d(0, 0, double(cal.up_sign)));
  const cv::Point2d lhs(top.x * dir[2] - dir[0], top.y * dir[2] - dir[1]);
  const cv::Point2d rhs(base[0] - top.x * base[2], base[1] - top.y * base[2]);
  const double den = lhs.dot(lhs);
  if (den < 1e-12) return std::nullopt;
  return rhs.dot(lhs) / den;
}

namespace {

// The steps after the object finding, per object: faces, Algorithms 1 and 2, the corrected
// centre and the cuboid. `found_from[n]`: the detection object n came from, or null.
void locate_found_objects(const PlaneCalibration& cal, const cv::Mat& bgr,
                          const LocateOptions& options, const std::vector<FoundObject>& found,
                          const std::vector<const detect::Detection*>& found_from,
                          const std::vector<ModelFaces>* model_faces, LocateReport& report);

LocateReport empty_report(const PlaneCalibration& cal) {
  LocateReport report;
  report.pose_known = cal.pose.has_value();
  report.pose_from_given_intrinsics = cal.pose && cal.pose->from_given_intrinsics;
  return report;
}

}  // namespace

LocateReport locate_objects_against_background(const PlaneCalibration& cal, const cv::Mat& bgr,
                                               const cv::Mat& empty, const LocateOptions& options) {
  const auto t_start = Clock::now();
  LocateReport report = empty_report(cal);
  report.object_finder = "background-difference";
  // The empty photo must be of the cell as calibrated: the board's corners where the
  // calibration put them (about a millisecond); only when they are not seen there (the board
  // moved, or was taken away) is the whole photo searched for it (about a second).
  if (!empty.empty() && empty.size() == cal.image_size && !cal.corners_in_image.empty()) {
    BackgroundCheckOptions check_options;
    check_options.search_whole_photo = false;
    BackgroundCheck check = check_background(empty, cal, check_options);
    if (check.matches && !check.board_checked) check = check_background(empty, cal, {});
    if (!check.matches && check.board_checked) {
      report.reason = check.reason;
      return report;
    }
  }
  BackgroundDifferenceOptions finding = options.background;
  finding.remove_shadows = finding.remove_shadows && options.finding.remove_shadows;
  BackgroundDifferenceReport diff = find_objects_against_background(cal, bgr, empty, finding);
  if (!diff.reason.empty()) {
    report.reason = diff.reason;
    return report;
  }
  if (diff.same_as_background)
    report.note =
        "the photo is the same as the background photo: nothing differs from the empty cell";
  report.timings.find_ms = ms_since(t_start);
  const std::vector<const detect::Detection*> found_from(diff.objects.size(), nullptr);
  locate_found_objects(cal, bgr, options, diff.objects, found_from, nullptr, report);
  report.timings.total_ms = ms_since(t_start);
  return report;
}

LocateReport locate_objects(const PlaneCalibration& cal, const cv::Mat& bgr,
                            const LocateOptions& options,
                            const std::vector<detect::Detection>* detections,
                            const std::vector<ModelFaces>* model_faces) {
  const auto t_start = Clock::now();
  LocateReport report = empty_report(cal);
  std::vector<FoundObject> found;
  std::vector<const detect::Detection*> found_from;
  auto t = Clock::now();
  if (model_faces) {
    report.object_finder = "segmentation-model";
    if (bgr.size() != cal.image_size) {
      report.reason = "the plane calibration was made for another image size";
      return report;
    }
    for (const ModelFaces& m : *model_faces) found.push_back(found_object_from_faces(m, cal));
    found_from.assign(found.size(), nullptr);
  } else if (detections) {
    report.object_finder = "detector";
    if (bgr.size() != cal.image_size) {
      report.reason = "the plane calibration was made for another image size";
      return report;
    }
    const auto model = estimate_board_appearance(cal, bgr);
    if (!model) {
      report.reason = "the board's squares could not be sampled";
      return report;
    }
    for (const detect::Detection& d : *detections) {
      FoundObject o = object_in_box(cal, *model, bgr, cv::Rect(d.box_in_image), options.finding);
      if (o.contour.empty()) continue;
      found.push_back(std::move(o));
      found_from.push_back(&d);
    }
  } else {
    BoardDifferenceReport diff = find_objects_on_board(cal, bgr, options.finding);
    if (!diff.reason.empty()) {
      report.reason = diff.reason;
      return report;
    }
    found = std::move(diff.objects);
    found_from.assign(found.size(), nullptr);
  }
  report.timings.find_ms = ms_since(t);
  locate_found_objects(cal, bgr, options, found, found_from, model_faces, report);
  report.timings.total_ms = ms_since(t_start);
  return report;
}

namespace {

void locate_found_objects(const PlaneCalibration& cal, const cv::Mat& bgr,
                          const LocateOptions& options, const std::vector<FoundObject>& found,
                          const std::vector<const detect::Detection*>& found_from,
                          const std::vector<ModelFaces>* model_faces, LocateReport& report) {
  auto t = Clock::now();
  for (size_t n = 0; n < found.size(); ++n) {
    const FoundObject& f = found[n];
    LocatedObject o;
    o.id = int(n) + 1;
    o.box_in_image = f.box_in_image;
    if (found_from[n]) {
      o.class_name = found_from[n]->class_name;
      o.score = found_from[n]->score;
    }
    o.silhouette = f.contour;
    if (f.touches_board_edge) o.warnings.push_back("partly outside the board");
    if (f.touches_image_border) o.warnings.push_back("touches the image border");
    o.naive_center_in_image = centroid(f.mask, f.box_in_image.tl());
    o.naive_center_mm = plane_from_pixel(cal, o.naive_center_in_image);
    const cv::Point2d box_center(f.box_in_image.x + (f.box_in_image.width - 1) * 0.5,
                                 f.box_in_image.y + (f.box_in_image.height - 1) * 0.5);
    o.box_center_mm = plane_from_pixel(cal, box_center);
    o.ratio_center_mm = plane_from_pixel_ratio(cal, o.naive_center_in_image);

    // Image direction of the plane's normal at the object.
    std::optional<cv::Point2d> up;
    if (cal.pose) {
      const auto above = pixel_from_plane(cal, {o.naive_center_mm.x, o.naive_center_mm.y, 10.0});
      const auto below = pixel_from_plane(cal, {o.naive_center_mm.x, o.naive_center_mm.y, 0.0});
      if (above && below && cv::norm(*above - *below) > 1e-6)
        up = (*above - *below) / cv::norm(*above - *below);
    }
    t = Clock::now();
    FaceSegmentation faces;
    if (model_faces) {
      faces = face_segmentation_from_model((*model_faces)[n], options.faces);
      o.score = (*model_faces)[n].score;
    } else if (up) {
      faces = segment_faces(bgr(f.box_in_image), f.mask, f.box_in_image.tl(), *up, options.faces);
    } else {
      faces.top_mask = f.mask.clone();
      faces.note = "no camera pose: the direction of the sides is unknown";
    }
    report.timings.segment_ms += ms_since(t);
    o.top_face = outline(faces.top_mask, f.box_in_image.tl());
    o.upper_edge = faces.upper_edge;
    o.lower_edge = faces.lower_edge;

    t = Clock::now();
    std::optional<cv::Point2d> v_ul;
    if (faces.has_visible_side) {
      if (auto initial = largest_min_distance_shift(faces.upper_edge, faces.lower_edge)) {
        if (auto refined = refine_shift(faces.upper_edge, faces.lower_edge, *initial, options.k)) {
          v_ul = refined->vector();
          o.shift_start_in_image = refined->start;
          o.shift_end_in_image = refined->end;
        }
      }
    }
    if (v_ul) {
      if (options.anchor == CorrectionAnchor::kTopFace) {
        std::vector<cv::Point2d> shifted;
        for (const cv::Point& p : o.top_face)
          shifted.push_back(plane_from_pixel(cal, cv::Point2d(p) + *v_ul));
        o.uniform_shift_center_mm = polygon_centroid(shifted);
        o.corrected_center_in_image = centroid(faces.top_mask, f.box_in_image.tl()) + *v_ul;
      } else {
        o.corrected_center_in_image = o.naive_center_in_image + 0.5 * *v_ul;
        o.uniform_shift_center_mm = plane_from_pixel(cal, *o.corrected_center_in_image);
      }
      if (cal.pose) {
        o.height_from_shift_mm =
            height_from_vertical(cal, *o.shift_end_in_image, *o.shift_start_in_image);
        if (auto e = height_from_edges(cal, o.upper_edge, o.lower_edge, options.height))
          o.height_from_edges_mm = e->height_mm;
        const std::optional<double> h = options.height_from_edges && o.height_from_edges_mm
                                            ? o.height_from_edges_mm
                                            : o.height_from_shift_mm;
        if (h && *h > 0) {
          std::vector<cv::Point2d> footprint;
          for (const cv::Point& p : o.top_face)
            if (auto q = plane_point_at_height(cal, cv::Point2d(p), *h)) footprint.push_back(*q);
          if (footprint.size() == o.top_face.size())
            o.corrected_pose_center_mm = polygon_centroid(footprint);
        }
      }
      o.corrected_center_mm =
          o.corrected_pose_center_mm ? o.corrected_pose_center_mm : o.uniform_shift_center_mm;
      o.corrected_method = o.corrected_pose_center_mm ? "pose-height" : "uniform-shift";
    } else {
      o.warnings.push_back(faces.note.empty() ? "no shift between top face and sides" : faces.note);
    }
    report.timings.correct_ms += ms_since(t);

    if (options.fit_cuboid && cal.pose) {
      t = Clock::now();
      std::vector<Cuboid> starts;
      if (v_ul && o.shift_start_in_image) {
        // Height guess from V_ul: image length of 1 mm of height at the object.
        const auto a =
            pixel_from_plane(cal, {o.corrected_center_mm->x, o.corrected_center_mm->y, 0});
        const auto b =
            pixel_from_plane(cal, {o.corrected_center_mm->x, o.corrected_center_mm->y, 1});
        if (a && b && cv::norm(*b - *a) > 1e-6) {
          if (auto s = footprint_start(cal, o.top_face, cv::norm(*v_ul) / cv::norm(*b - *a)))
            starts.push_back(*s);
        }
      }
      for (double h : {15.0, 40.0})
        if (auto s = footprint_start(cal, o.top_face.empty() ? o.silhouette : o.top_face, h))
          starts.push_back(*s);
      // The edges' height is usually within a millimetre: one start from it is enough, and the
      // others (which cost a Levenberg-Marquardt run each) are tried only when it fits badly.
      CuboidFitReport fit;
      if (o.height_from_edges_mm && !o.top_face.empty())
        if (auto s = footprint_start(cal, o.top_face, *o.height_from_edges_mm)) {
          fit = fit_cuboid(cal, o.silhouette, o.upper_edge, {*s}, options.cuboid);
          starts.insert(starts.begin(), *s);
        }
      if (!fit.cuboid || !fit.reliable) {
        CuboidFitReport all = fit_cuboid(cal, o.silhouette, o.upper_edge, starts, options.cuboid);
        if (all.cuboid && (!fit.cuboid || all.rms_px < fit.rms_px)) fit = std::move(all);
      }
      if (fit.cuboid) {
        o.cuboid = fit.cuboid;
        o.cuboid_rms_px = fit.rms_px;
        if (!fit.reliable) o.warnings.push_back(fit.reason);
      }
      report.timings.cuboid_ms += ms_since(t);
    }
    o.reliable = o.warnings.empty();
    report.objects.push_back(std::move(o));
  }
}

}  // namespace

}  // namespace camruler::plane
