// Two objects of different colour lying against each other form one connected region. They are
// told apart from one multi-coloured object (a card with a coloured band) by shape: each of the
// two colour parts is compact on its own while their union is not, whereas a card's band and body
// together make one rectangle. The region is then split along their common edge.
#pragma once

#include <opencv2/core.hpp>

#include <vector>

namespace camruler::measure {

struct TouchingSplitOptions {
  double min_part_fraction = 0.15;  // each part's share of the region
  double min_part_solidity = 0.9;   // area / convex hull area of each part
  double max_union_solidity = 0.9;  // the region itself must be clearly less compact
  double min_colour_distance = 30;  // between the parts' mean colours (CIE Lab units)
};

// `region`: CV_8U mask of one connected region; `bgr`: the image it lies in (CV_8UC3, same size).
// The region's parts (CV_8U masks, same size, covering it), or the region alone when it is one
// object. Deterministic: the clustering is seeded from the pixels.
std::vector<cv::Mat> split_touching_objects(const cv::Mat& region, const cv::Mat& bgr,
                                            const TouchingSplitOptions& options);

}  // namespace camruler::measure
