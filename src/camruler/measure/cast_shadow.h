// Cast shadows on paper: a shadow darkens the paper but keeps its colour, apart from the tint of
// the light that still reaches it (daylight shadows turn blue), while an object has a colour of
// its own. A shadow belongs to no object, so it is cut off an object's region wherever it lies
// outside the object's own (non-shadow-like) part.
#pragma once

#include <opencv2/core.hpp>

namespace camruler::measure {

struct CastShadowOptions {
  double min_luma_ratio = 0.25;  // darker than this is a dark object, not shadowed paper
  double max_luma_ratio = 0.93;  // lighter than this is bare paper
  double max_chroma = 0.22;      // relative colour shift a tinted shadow can have
  // The object's own part must be this share of the region for the rest to be cut as shadow
  // (a grey or black object is shadow-coloured throughout and is kept whole).
  double min_own_fraction = 0.3;
};

// Pixels that could be paper in shadow (CV_8U, 255), from the luma ratio to paper and the
// relative chroma difference (paper_chroma_difference), both CV_32F of one size.
cv::Mat shadow_like_pixels(const cv::Mat& luma_ratio, const cv::Mat& chroma,
                           const CastShadowOptions& options);

// Pixels whose colour shift from paper points the way the mean shift over `core` does, at least
// half as far (CV_8U, 255): the object's own colour, also where it is shaded. A shadow's tint
// (the blue of skylight) points elsewhere unless the object is of that colour itself. All zero
// when the core is too grey to have a direction: its mean shift is under `min_mean_shift`.
cv::Mat coloured_like(const cv::Mat& bgr_u8, const cv::Mat& paper_bgr_f32, const cv::Mat& core,
                      double min_mean_shift = 0.1);

// The shadow-like pixels that cannot be the object's own surface in other light: those not of
// the colour of its `core` (coloured_like). None for a grey core: a grey object shades into
// shadow-like greys, under a glare or a gradient, without any shadow, so it is kept whole.
cv::Mat foreign_shadow(const cv::Mat& shadow_like, const cv::Mat& bgr_u8,
                       const cv::Mat& paper_bgr_f32, const cv::Mat& core);

// `region` (CV_8U) without the shadow-like pixels outside its own part's convex hull (prints and
// dark bands inside the outline stay). The region is returned unchanged when its own part is too
// small to tell the object from its shadow.
cv::Mat without_cast_shadow(const cv::Mat& region, const cv::Mat& shadow_like,
                            const CastShadowOptions& options);

// CV_8U mask with every hole filled: the holes of a region are part of its outline's inside.
cv::Mat with_holes_filled(const cv::Mat& mask);

}  // namespace camruler::measure
