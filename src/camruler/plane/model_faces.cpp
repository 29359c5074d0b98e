#include "camruler/plane/model_faces.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cctype>

namespace camruler::plane {
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower((unsigned char)c));
  return s;
}

int find_name(const std::vector<std::string>& names, const std::vector<std::string>& wanted) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    for (const std::string& w : wanted)
      if (lower(names[i]) == lower(w)) return int(i);
  }
  return -1;
}

// An instance's mask pasted into `frame` (image pixels), CV_8U of the frame's size.
cv::Mat in_frame(const detect::InstanceMask& m, const cv::Rect& frame) {
  cv::Mat out = cv::Mat::zeros(frame.size(), CV_8U);
  const cv::Rect common = m.roi_in_image & frame;
  if (!common.empty() && !m.mask.empty())
    m.mask(common - m.roi_in_image.tl()).copyTo(out(common - frame.tl()));
  return out;
}

// A top face's mask grown by touch_px, over its roi grown as much.
struct GrownTop {
  cv::Rect frame;
  cv::Mat mask;
};
GrownTop grow(const detect::InstanceMask& top, int touch_px) {
  GrownTop g;
  g.frame = cv::Rect(top.roi_in_image.x - touch_px, top.roi_in_image.y - touch_px,
                     top.roi_in_image.width + 2 * touch_px, top.roi_in_image.height + 2 * touch_px);
  g.mask = in_frame(top, g.frame);
  const int k = 2 * touch_px + 1;
  cv::dilate(g.mask, g.mask, cv::getStructuringElement(cv::MORPH_ELLIPSE, {k, k}));
  return g;
}

// Pixels of `side` within the grown top.
int contact(const GrownTop& top, const detect::InstanceMask& side) {
  const cv::Rect common = top.frame & side.roi_in_image;
  if (common.empty() || side.mask.empty()) return 0;
  return cv::countNonZero(top.mask(common - top.frame.tl()) &
                          side.mask(common - side.roi_in_image.tl()));
}

// The object's masks over the bounding box of its top and paired sides.
ModelFaces assemble(const detect::SegmentedDetection& top,
                    const std::vector<const detect::SegmentedDetection*>& sides) {
  ModelFaces o;
  o.score = top.detection.score;
  o.side_instances = int(sides.size());
  cv::Rect frame = top.mask.roi_in_image;
  for (const auto* s : sides) frame |= s->mask.roi_in_image;
  cv::Mat top_mask = in_frame(top.mask, frame);
  cv::Mat side_mask = cv::Mat::zeros(frame.size(), CV_8U);
  for (const auto* s : sides) side_mask |= in_frame(s->mask, frame);
  side_mask &= ~top_mask;
  const cv::Rect used = cv::boundingRect(top_mask | side_mask);
  o.box_in_image = used + frame.tl();
  o.top_mask = top_mask(used).clone();
  o.side_mask = side_mask(used).clone();
  return o;
}

}  // namespace

std::optional<FaceClasses> face_classes(const std::vector<std::string>& names,
                                        const ModelFacesOptions& options) {
  const int top = find_name(names, options.top_names);
  const int side = find_name(names, options.side_names);
  if (top >= 0 && side >= 0 && top != side) return FaceClasses{top, side, true};
  if (names.size() == 2) return FaceClasses{0, 1, false};
  return std::nullopt;
}

ModelFacesReport pair_faces(const std::vector<detect::SegmentedDetection>& instances,
                            const FaceClasses& classes, const ModelFacesOptions& options) {
  std::vector<const detect::SegmentedDetection*> tops, sides;
  for (const auto& s : instances) {
    if (s.mask.area() < options.min_area_px) continue;
    if (s.detection.class_id == classes.top) tops.push_back(&s);
    if (s.detection.class_id == classes.side) sides.push_back(&s);
  }
  std::vector<GrownTop> grown;
  for (const auto* t : tops) grown.push_back(grow(t->mask, options.touch_px));
  std::vector<std::vector<const detect::SegmentedDetection*>> paired(tops.size());
  ModelFacesReport report;
  for (const auto* s : sides) {
    int best = -1, most = 0;
    for (std::size_t t = 0; t < tops.size(); ++t) {
      const int c = contact(grown[t], s->mask);
      if (c > most) best = int(t), most = c;
    }
    if (best < 0) {
      ++report.unpaired_sides;
    } else {
      paired[std::size_t(best)].push_back(s);
    }
  }
  for (std::size_t t = 0; t < tops.size(); ++t)
    report.objects.push_back(assemble(*tops[t], paired[t]));
  return report;
}

FoundObject found_object_from_faces(const ModelFaces& faces, const PlaneCalibration& cal) {
  FoundObject o;
  o.box_in_image = faces.box_in_image;
  o.mask = faces.top_mask | faces.side_mask;
  o.area_px = cv::countNonZero(o.mask);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(o.mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  auto largest = std::max_element(contours.begin(), contours.end(),
                                  [](const auto& a, const auto& b) { return a.size() < b.size(); });
  if (largest != contours.end()) {
    for (cv::Point& p : *largest) o.contour.push_back(p + faces.box_in_image.tl());
  }
  const cv::Rect image(cv::Point(0, 0), cal.image_size);
  const cv::Rect& b = faces.box_in_image;
  o.touches_image_border =
      b.x <= 0 || b.y <= 0 || b.br().x >= image.br().x || b.br().y >= image.br().y;
  // Half a millimetre of slack: the outline is pixel-quantised.
  const cv::Rect2d squares(-0.5, -0.5, cal.board_size_mm.width + 1, cal.board_size_mm.height + 1);
  for (const cv::Point& p : o.contour) {
    if (!squares.contains(plane_from_pixel(cal, cv::Point2d(p)))) o.touches_board_edge = true;
  }
  return o;
}

FaceSegmentation face_segmentation_from_model(const ModelFaces& faces,
                                              const FaceSegmentationOptions& options) {
  FaceSegmentation f;
  f.top_mask = faces.top_mask.clone();
  f.side_mask = faces.side_mask.clone();
  split_edges(f.top_mask, f.side_mask, faces.box_in_image.tl(), f.upper_edge, f.lower_edge);
  const double side = cv::countNonZero(f.side_mask);
  const double all = cv::countNonZero(f.top_mask | f.side_mask);
  f.has_visible_side = side > 0 && side >= options.min_side_fraction * all &&
                       !f.upper_edge.empty() && !f.lower_edge.empty();
  if (!f.has_visible_side) f.note = "the segmentation model found no visible side";
  return f;
}

}  // namespace camruler::plane
