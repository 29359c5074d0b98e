#include "camruler/solid/face_segmentation.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace camruler::solid {

void split_edges(const cv::Mat& top, const cv::Mat& side, const cv::Point& offset,
                 std::vector<cv::Point2d>& upper, std::vector<cv::Point2d>& lower) {
  upper.clear();
  lower.clear();
  const cv::Mat silhouette = top | side;
  const cv::Mat k5 = cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5});
  cv::Mat side_grown, top_grown, inner;
  cv::dilate(side, side_grown, k5);
  cv::dilate(top, top_grown, k5);
  // Pad so that a silhouette touching the box's border still has a background around it.
  cv::Mat padded;
  cv::copyMakeBorder(silhouette, padded, 2, 2, 2, 2, cv::BORDER_CONSTANT, 0);
  cv::erode(padded, inner, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  inner = inner(cv::Rect(2, 2, silhouette.cols, silhouette.rows)).clone();
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(top.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  for (const auto& c : contours)
    for (const cv::Point& p : c)
      if (side_grown.at<uint8_t>(p) && inner.at<uint8_t>(p)) upper.emplace_back(p + offset);
  contours.clear();
  cv::findContours(silhouette.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  for (const auto& c : contours)
    for (const cv::Point& p : c)
      if (!top_grown.at<uint8_t>(p)) lower.emplace_back(p + offset);
}

namespace {

// Whether clusters a and b (labels in `label`, centres `distance` Lab units apart) are one face.
// Compares the mean colours of the two bands 2-4 px on either side of their common boundary:
// across an edge between two faces they differ by about the whole centre distance, across a
// split of one shaded face by little (the shade changes slowly). Too short a boundary (noise
// speckle, or the clusters do not touch) counts as one face only when they are interleaved.
bool same_face(const cv::Mat& lab, const cv::Mat& label, int a, int b, double distance,
               const FaceSegmentationOptions& options) {
  const cv::Mat in_a = label == a, in_b = label == b;
  cv::Mat to_a, to_b;
  cv::distanceTransform(~in_a, to_a, cv::DIST_L2, 3);
  cv::distanceTransform(~in_b, to_b, cv::DIST_L2, 3);
  const cv::Mat band_a = in_a & (to_b >= 2) & (to_b <= 4);
  const cv::Mat band_b = in_b & (to_a >= 2) & (to_a <= 4);
  const int na = cv::countNonZero(band_a), nb = cv::countNonZero(band_b);
  if (na < 20 || nb < 20) {
    // No common edge of some length: interleaved speckle merges, separate regions do not.
    const int touching = cv::countNonZero(in_a & (to_b <= 1.5));
    return touching > 0.3 * std::min(cv::countNonZero(in_a), cv::countNonZero(in_b));
  }
  const cv::Scalar mean_a = cv::mean(lab, band_a), mean_b = cv::mean(lab, band_b);
  const double step =
      std::sqrt(std::pow(mean_a[0] - mean_b[0], 2) + std::pow(mean_a[1] - mean_b[1], 2) +
                std::pow(mean_a[2] - mean_b[2], 2));
  return step < options.min_step_fraction * distance;
}

}  // namespace

FaceSegmentation segment_faces(const cv::Mat& bgr_roi, const cv::Mat& mask, const cv::Point& offset,
                               const cv::Point2d& up, const FaceSegmentationOptions& options) {
  FaceSegmentation out;
  out.top_mask = cv::Mat::zeros(mask.size(), CV_8U);
  out.side_mask = cv::Mat::zeros(mask.size(), CV_8U);
  cv::Mat filtered, lab;
  cv::bilateralFilter(bgr_roi, filtered, options.bilateral_diameter, 25, 5);
  filtered.convertTo(filtered, CV_32FC3, 1.0 / 255);
  cv::cvtColor(filtered, lab, cv::COLOR_BGR2Lab);
  // Cluster the interior only: boundary pixels mix the object with the board.
  cv::Mat interior;
  cv::erode(mask, interior, cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5}));
  std::vector<cv::Point> where;
  cv::findNonZero(interior, where);
  if (where.size() < 30) {
    out.top_mask = mask.clone();
    out.note = "object too small to split into faces";
    return out;
  }
  // Subsample for speed: k-means needs a few thousand pixels, not all of them.
  const size_t stride = std::max<size_t>(1, where.size() / 4000);
  cv::Mat samples(int((where.size() + stride - 1) / stride), 3, CV_32F);
  for (size_t k = 0, r = 0; k < where.size(); k += stride, ++r) {
    const cv::Vec3f v = lab.at<cv::Vec3f>(where[k]);
    for (int c = 0; c < 3; ++c) samples.at<float>(int(r), c) = v[c];
  }
  const int k = std::min(options.clusters, samples.rows);
  cv::Mat labels, centers;
  cv::RNG& rng = cv::theRNG();
  const uint64_t saved = rng.state;
  rng.state = 0x2545F4914F6CDD1Dull;  // deterministic: same photo, same faces
  cv::kmeans(samples, k, labels,
             cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.1), 3,
             cv::KMEANS_PP_CENTERS, centers);
  rng.state = saved;
  // Assign every mask pixel to its nearest centre.
  cv::Mat label(mask.size(), CV_8S, cv::Scalar(-1));
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x) {
      if (!mask.at<uint8_t>(y, x)) continue;
      const cv::Vec3f v = lab.at<cv::Vec3f>(y, x);
      int best = 0;
      double best_d = 1e30;
      for (int c = 0; c < k; ++c) {
        const double d = std::pow(v[0] - centers.at<float>(c, 0), 2) +
                         std::pow(v[1] - centers.at<float>(c, 1), 2) +
                         std::pow(v[2] - centers.at<float>(c, 2), 2);
        if (d < best_d) best_d = d, best = c;
      }
      label.at<int8_t>(y, x) = int8_t(best);
    }
  // Merge clusters that are one face: closer than merge_distance and without a sharp step
  // between them. k-means also splits one face along its brightness gradient or by noise;
  // two faces differ by a step at their common edge, a gradient does not (see same_face).
  std::vector<int> group(static_cast<size_t>(k));
  for (int a = 0; a < k; ++a) group[size_t(a)] = a;
  for (int a = 0; a < k; ++a)
    for (int b = a + 1; b < k; ++b) {
      const double d = cv::norm(centers.row(a), centers.row(b));
      if (d >= options.merge_distance) continue;
      if (d >= options.step_min_distance && !same_face(lab, label, a, b, d, options)) continue;
      const int from = group[size_t(b)], to = group[size_t(a)];
      for (int& g : group)
        if (g == from) g = to;
    }
  cv::Mat assigned(mask.size(), CV_8S, cv::Scalar(-1));
  std::vector<double> up_sum(static_cast<size_t>(k), 0.0);
  std::vector<int> count(static_cast<size_t>(k), 0);
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x) {
      const int c = label.at<int8_t>(y, x);
      if (c < 0) continue;
      const int g = group[size_t(c)];
      assigned.at<int8_t>(y, x) = int8_t(g);
      if (interior.at<uint8_t>(y, x)) {
        up_sum[size_t(g)] += x * up.x + y * up.y;
        ++count[size_t(g)];
      }
    }
  const int total = cv::countNonZero(mask);
  int top = -1;
  double top_up = -1e30;
  for (int g = 0; g < k; ++g) {
    if (count[size_t(g)] < 0.1 * total) continue;
    const double mean_up = up_sum[size_t(g)] / count[size_t(g)];
    if (mean_up > top_up) top_up = mean_up, top = g;
  }
  if (top < 0) {
    out.top_mask = mask.clone();
    out.note = "no face covers a tenth of the object";
    return out;
  }
  cv::Mat top_mask = (assigned == top) & mask;
  const cv::Mat k5 = cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5});
  cv::morphologyEx(top_mask, top_mask, cv::MORPH_OPEN, k5);
  cv::morphologyEx(top_mask, top_mask, cv::MORPH_CLOSE, k5);
  // The top face is one connected region: keep the largest, filled.
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(top_mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  if (contours.empty()) {
    out.top_mask = mask.clone();
    out.note = "the top face vanished after cleaning";
    return out;
  }
  size_t best = 0;
  for (size_t c = 1; c < contours.size(); ++c)
    if (cv::contourArea(contours[c]) > cv::contourArea(contours[best])) best = c;
  out.top_mask.setTo(0);
  cv::drawContours(out.top_mask, contours, int(best), cv::Scalar(255), cv::FILLED);
  out.top_mask &= mask;
  out.side_mask = mask & ~out.top_mask;
  cv::morphologyEx(out.side_mask, out.side_mask, cv::MORPH_OPEN,
                   cv::getStructuringElement(cv::MORPH_ELLIPSE, {3, 3}));
  const int side_area = cv::countNonZero(out.side_mask);
  out.has_visible_side = side_area >= options.min_side_fraction * total;
  if (!out.has_visible_side) {
    out.note = "no visible side (seen straight down, or a side shaded like the top)";
    return out;
  }
  split_edges(out.top_mask, out.side_mask, offset, out.upper_edge, out.lower_edge);
  // A side is the top's edge extruded down along -up, so a true E_u point has side pixels just
  // below it. Boundary slivers beside the top (mixed pixels where the top meets the board) give
  // E_u points with nothing below, which Algorithm 1 would pick as the largest distance.
  std::erase_if(out.upper_edge, [&](const cv::Point2d& p) {
    for (double t : {2.0, 4.0, 6.0}) {
      const cv::Point q(int(std::lround(p.x - offset.x - t * up.x)),
                        int(std::lround(p.y - offset.y - t * up.y)));
      if (q.inside(cv::Rect(0, 0, mask.cols, mask.rows)) && out.side_mask.at<uint8_t>(q))
        return false;
    }
    return true;
  });
  if (out.upper_edge.size() < 5 || out.lower_edge.size() < 5) {
    out.has_visible_side = false;
    out.note = "the edges between top, sides and plane are too short";
  }
  return out;
}

}  // namespace camruler::solid
