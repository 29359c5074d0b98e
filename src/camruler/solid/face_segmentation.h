// Model-free split of an object's silhouette into its top face S_u and the rest S_l (the visible
// sides), and the two edges of M-Calib: E_u, where the top face meets the sides, and E_l, where
// the sides meet the plane.
//
// Why it works without a model: a box's faces are planes, so under any light each face has one
// nearly uniform shade, and the faces' shades differ because their normals differ. After an
// edge-preserving (bilateral) filter, the silhouette's colours are clustered (k-means, k = 3,
// clusters closer than `merge_distance` merged, so a box showing one side gives two clusters);
// the top face is the cluster that lies furthest "up" in the image, where "up" is the image
// direction of the plane's normal at the object (from the camera pose, estimated from the board
// when no intrinsics are given): the sides of a box always hang below its top face. Lighting
// changes the shades but not this order, so no threshold on brightness is needed.
// Limits: a side lit exactly like the top merges with it (reported as no visible side), and
// textured or printed boxes break the one-shade-per-face assumption.
#pragma once

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace camruler::solid {

struct FaceSegmentationOptions {
  int clusters = 3;
  // Lab units: clusters closer than merge_distance are one face unless a sharp step separates
  // them (mean colours 2-4 px either side of their boundary differ by more than
  // min_step_fraction of the centre distance: two faces meeting at an edge, not one face's
  // shading); closer than step_min_distance they are always one face.
  double merge_distance = 7.0;
  double step_min_distance = 2.0;
  double min_step_fraction = 0.5;
  double min_side_fraction = 0.03;  // smaller side areas count as "no visible side"
  int bilateral_diameter = 7;
};

struct FaceSegmentation {
  cv::Mat top_mask;                     // S_u, CV_8U, same size as the object mask
  cv::Mat side_mask;                    // S_l
  std::vector<cv::Point2d> upper_edge;  // E_u, image pixels
  std::vector<cv::Point2d> lower_edge;  // E_l, image pixels
  bool has_visible_side = false;
  std::string note;  // why the split is missing or doubtful
};

// `bgr_roi` and `mask` cover the same box, whose top-left corner is `offset` in the image;
// `up_in_image` is the unit image direction of the plane's normal (towards the camera).
FaceSegmentation segment_faces(const cv::Mat& bgr_roi, const cv::Mat& mask, const cv::Point& offset,
                               const cv::Point2d& up_in_image,
                               const FaceSegmentationOptions& options);

// E_u and E_l from given masks (also for a segmentation model's masks): E_u are the top face's
// boundary pixels next to the sides, E_l the silhouette's boundary pixels that are not the top
// face's.
void split_edges(const cv::Mat& top_mask, const cv::Mat& side_mask, const cv::Point& offset,
                 std::vector<cv::Point2d>& upper_edge, std::vector<cv::Point2d>& lower_edge);

}  // namespace camruler::solid
