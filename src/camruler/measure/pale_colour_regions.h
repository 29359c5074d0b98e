// Pale coloured objects on paper (a pastel sticky note, a pink pad): their colour departs from the
// paper's by more than the paper's own colour noise, though by too little for the object threshold.
// A cast shadow darkens the paper instead, and the penumbra of a shadow (tinted by the light that
// still reaches it) is a thin band against the object that casts it, so a region is taken only when
// it is compact, large and not against a larger object already found.
#pragma once

#include <opencv2/core.hpp>

namespace camruler::measure {

struct PaleColourOptions {
  double min_area_mm2 = 150.0;
  double min_solidity = 0.85;     // area / convex hull area: a note, not a penumbra crescent
  double noise_factor = 3.0;      // robust deviations of the paper's chroma above its median
  double min_chroma = 0.05;       // relative chroma shift, whatever the noise
  double max_shadow_share = 0.5;  // of its pixels that may be shadow-like
  // An object it touches may have at most this share of its area: against a larger object a pale
  // band is that object's penumbra or tinted side.
  double max_touching_share = 0.5;
};

// `bgr` (CV_8UC3) and `paper_bgr` (CV_32FC3): the rectified photo and the expected bare paper;
// `chroma`: CV_32F relative chroma shift from paper (paper_chroma_difference); `shadow_like`,
// `objects` and `on_sheet`: CV_8U masks of the same size (pixels that could be shadowed paper, the
// objects found so far, the paper). Returns CV_8U, 255 on each pale coloured region on the paper.
cv::Mat pale_colour_regions(const cv::Mat& bgr, const cv::Mat& paper_bgr, const cv::Mat& chroma,
                            const cv::Mat& shadow_like, const cv::Mat& objects,
                            const cv::Mat& on_sheet, double px_per_mm,
                            const PaleColourOptions& options);

}  // namespace camruler::measure
