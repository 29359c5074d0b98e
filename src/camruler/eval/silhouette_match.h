// Matching reported objects to true objects by image position: a report belongs to the true
// object whose silhouette contains the report's centre; when several silhouettes contain it
// (one object in front of another), to the one whose centroid is nearest.
//
//   std::vector<int> owner = match_to_silhouettes(centers, silhouettes);  // -1: no object
#pragma once

#include <opencv2/core.hpp>

#include <vector>

namespace camruler::eval {

// Even-odd rule (a point exactly on an edge may fall either way). A polygon with fewer than three
// vertices contains nothing.
bool polygon_contains(const std::vector<cv::Point2d>& polygon, const cv::Point2d& point);

// The mean of the vertices (the convention of the mono_dev reference scorer, kept so that both
// scorers agree); the origin for an empty polygon.
cv::Point2d vertex_centroid(const std::vector<cv::Point2d>& polygon);

// For each point, the index of the silhouette it belongs to, or -1. Ties in centroid distance
// go to the lower index.
std::vector<int> match_to_silhouettes(const std::vector<cv::Point2d>& points,
                                      const std::vector<std::vector<cv::Point2d>>& silhouettes);

}  // namespace camruler::eval
