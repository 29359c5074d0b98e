// Pale objects on paper (a white card, a pale sticky note) differ from the paper by too little
// colour to be found by their ratio to it, but their outline still shows: a brightness step and
// the thin shadow line an object's edge casts. This finds the closed outlines in a rectified
// brightness image and returns the regions they enclose.
#pragma once

#include <opencv2/core.hpp>

namespace camruler::measure {

struct EnclosedRegionOptions {
  double min_area_mm2 = 15.0;
  // Edge strength, in units of the paper's own gradient noise, above which a step is an outline.
  double noise_factor = 6.0;
  // Smallest step of brightness ratio (fraction of the paper's brightness) that counts as an
  // edge, whatever the noise: printed text and paper grain are below it once blurred.
  double min_step = 0.012;
  // Gaps in an outline (where the card's edge is as bright as the paper) closed before filling.
  double gap_mm = 1.0;
  // A region whose mean brightness departs from paper's by less than this is bare paper inside
  // a loop of handwriting or a drawn box unless it is at least min_paper_like_area_mm2 (a white
  // card is far larger than any letter).
  double paper_like_departure = 0.06;
  double min_paper_like_area_mm2 = 500.0;
};

// `luma_ratio`: CV_32F, brightness / expected bare-paper brightness on a grid of `px_per_mm`;
// `on_sheet`: CV_8U, the pixels known to be paper or objects on it. Returns CV_8U, 255 on every
// region enclosed by an outline (its edge band included) that does not reach the border of
// `on_sheet`, so that the bare paper around objects is never returned. Each region ends one pixel
// short of the outline's innermost edge pixels (where the brightness changes fastest): on a white
// card, the inner side of the dark line that its edge and contact shadow draw, so the top face.
cv::Mat regions_enclosed_by_edges(const cv::Mat& luma_ratio, const cv::Mat& on_sheet,
                                  double px_per_mm, const EnclosedRegionOptions& options);

}  // namespace camruler::measure
